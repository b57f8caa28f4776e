// The graph loader and validator: a graph file (with the files it extends, as a bundle) is
// loaded, then validated against stages whose specs use every kind of port and parameter.
#include "fuzz_input.h"

#include <graph.h>
#include <host_registry.h>
#include <pipeline_file.h>

#include <pipe/error.h>
#include <pipe/sdk.h>

namespace {

using namespace pipeline;

struct Source : Stage {
  Source() : Stage("fuzz.source", "Makes a matrix.") {}
  Output<Matrix> matrix = output<Matrix>("matrix", "A matrix.");
  Output<Table> table = output<Table>("table", "A table.");
  Param<int> rows = param("rows", 3, "Rows.").range(1, 1000);
  Param<double> scale = param("scale", 1.0, "Scale.").range(-1e6, 1e6).unit("m");
  Param<std::string> mode = param("mode", "fast", "Mode.").choices({"fast", "exact"});
  Param<bool> flag = param("flag", false, "A flag.");
  void run(Context&) const override {}
};

struct Sink : Stage {
  Sink() : Stage("fuzz.sink", "Takes values.") {}
  Input<Matrix> x = input<Matrix>("x", "A matrix.");
  Input<Table> table = optional_input<Table>("table", "An optional table.");
  InputList<Value> any = input_list<Value>("any", "Any values.");
  Output<Matrix> y = output<Matrix>("y", "A matrix.");
  Param<std::vector<double>> weights = param("weights", std::vector<double>{1.0, 2.0}, "Weights.").range(0, 10);
  Param<std::vector<std::string>> names = param("names", std::vector<std::string>{}, "Names.");
  Param<std::filesystem::path> file = param("file", std::filesystem::path(), "An input file.").existing();
  Param<nlohmann::json> options = param("options", nlohmann::json::object(), "Options.");
  Param<int64_t> count = param<int64_t>("count", 0, "A count.").required();
  void run(Context&) const override {}
};

const HostRegistry& registry() {
  static HostRegistry* r = [] {
    auto* registry = new HostRegistry();
    registry->stage<Source>();
    registry->stage<Sink>();
    return registry;
  }();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto dir = fuzz::write_bundle(data, size, "graph.yaml");
  Diagnostics diagnostics;
  PipelineDecl decl = load_pipeline(dir / "graph.yaml", diagnostics);
  if (!diagnostics.empty()) return 0;
  apply_overrides(decl, {"a.rows=4", "b.weights=[1, 2]"}, diagnostics);
  try {
    build_graph(decl, registry());
  } catch (const ConfigError&) {
  }
  return 0;
}
