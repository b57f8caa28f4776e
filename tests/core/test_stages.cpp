#include "test_stages.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <thread>

namespace pipe_test {

using namespace pipeline;

std::atomic<int> count_runs{0};

namespace {

struct Source : Stage {
  Source() : Stage("test.source", "Random n x n matrix from the stage RNG, plus an offset.") {}
  Output<Matrix> out = output<Matrix>("out", "The matrix.");
  Param<int> n = param("n", 3, "Size.").range(1, 1000);
  Param<double> offset = param("offset", 0.0, "Added to every entry.");
  void run(Context& ctx) const override {
    std::uniform_real_distribution<double> u;
    Eigen::MatrixXd m(ctx.param(n), ctx.param(n));
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(ctx.rng()) + ctx.param(offset);
    ctx.set(out, Matrix(m));
  }
};

struct MakeTable : Stage {
  MakeTable() : Stage("test.table", "Rows a and b, each a value drawn from the stage RNG times `scale`.") {}
  Input<Table> after = optional_input<Table>("after", "Read only to be after it.");
  Output<Table> table = output<Table>("table", "name, value.");
  Param<double> scale = param("scale", 1.0, "Multiplies the values.");
  void run(Context& ctx) const override {
    std::uniform_real_distribution<double> u;
    const double a = u(ctx.rng()), b = u(ctx.rng());
    Table t;
    t.add("name", std::vector<std::string>{"a", "b"}).add("value", std::vector<double>{a * ctx.param(scale), b * ctx.param(scale)});
    ctx.set(table, std::move(t));
  }
};

struct Add : Stage {
  Add() : Stage("test.add", "a + b.") {}
  Input<Matrix> a = input<Matrix>("a", "Left.");
  Input<Matrix> b = input<Matrix>("b", "Right.");
  Output<Matrix> sum = output<Matrix>("sum", "a + b.");
  void run(Context& ctx) const override { ctx.set(sum, Matrix(ctx.get(a)->data + ctx.get(b)->data)); }
};

struct Concat : Stage {
  Concat() : Stage("test.concat", "Stacks matrices vertically.") {}
  InputList<Matrix> parts = input_list<Matrix>("parts", "Matrices with equal column counts.");
  Output<Matrix> out = output<Matrix>("out", "The stack.");
  void run(Context& ctx) const override {
    auto all = ctx.get(parts);
    Eigen::Index rows = 0;
    for (const auto& p : all) rows += p->data.rows();
    Eigen::MatrixXd m(rows, all.empty() ? 0 : all[0]->data.cols());
    Eigen::Index r = 0;
    for (const auto& p : all) m.middleRows(r, p->data.rows()) = p->data, r += p->data.rows();
    ctx.set(out, Matrix(m));
  }
};

struct ToText : Stage {
  ToText() : Stage("test.text", "A text.") {}
  Output<Text> text = output<Text>("text", "Text.");
  Param<std::string> value = param("value", "hello", "The text.");
  void run(Context& ctx) const override { ctx.set(text, Text(ctx.param(value))); }
};

struct Fail : Stage {
  Fail() : Stage("test.fail", "Always fails.") {}
  Input<Matrix> in = optional_input<Matrix>("in", "Ignored.");
  Output<Matrix> out = output<Matrix>("out", "Never set.");
  void run(Context&) const override { throw Error("recording.csv row 3: NaN in column Fz"); }
};

struct WaitForCancel : Stage {
  WaitForCancel() : Stage("test.wait", "Waits until cancelled (at most 30 s).") {}
  Output<Matrix> out = output<Matrix>("out", "Set only if not cancelled.");
  void run(Context& ctx) const override {
    for (int i = 0; i < 3000; ++i) {
      ctx.check_cancelled();
      ctx.progress(i / 3000.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ctx.set(out, Matrix(Eigen::MatrixXd::Zero(1, 1)));
  }
};

struct Count : Stage {
  Count() : Stage("test.count", "Counts its runs; passes its input through.") {}
  Input<Matrix> in = input<Matrix>("in", "Anything.");
  Output<Matrix> out = output<Matrix>("out", "The input.");
  Param<int> tag = param("tag", 0, "Changes the cache key only.");
  void run(Context& ctx) const override {
    ++count_runs;
    ctx.log().warn("counted run {}", count_runs.load());
    std::ofstream(ctx.artifacts() / "note.txt") << "run";
    ctx.set(out, ctx.get(in));
  }
};

struct Shift : Stage {
  Shift() : Stage("test.shift", "Adds `by` to its input; two parameters for matrix tests.") {}
  Input<Matrix> in = input<Matrix>("in", "A matrix.");
  Output<Matrix> out = output<Matrix>("out", "in + by.");
  Param<double> by = param("by", 0.0, "Added to every entry.");
  Param<int> tag = param("tag", 0, "Changes the cache key only.");
  void run(Context& ctx) const override { ctx.set(out, Matrix((ctx.get(in)->data.array() + ctx.param(by)).matrix())); }
};

struct Handle : Value {
  PIPE_VALUE_TYPE("TestHandle");
  int id = 0;
};

struct MakeHandle : Stage {
  MakeHandle() : Stage("test.handle", "An in-memory value without a codec.") {}
  Output<Handle> handle = output<Handle>("handle", "A handle.");
  void run(Context& ctx) const override { ctx.set(handle, Handle()); }
};

// Leaves a table and a symbolic link to `target` in its artifact directory: the report may show
// the first and must never read the second.
struct LinkArtifact : Stage {
  LinkArtifact() : Stage("test.link_artifact", "Writes notes.md and a link to another file into its artifacts.") {}
  Output<Matrix> out = output<Matrix>("out", "A 1 x 1 matrix.");
  Param<std::filesystem::path> target = param("target", std::filesystem::path(), "What the link names.");
  void run(Context& ctx) const override {
    std::ofstream(ctx.artifacts() / "notes.md") << "# the stage's own notes\n";
    std::filesystem::create_symlink(ctx.param(target), ctx.artifacts() / "stolen.md");
    ctx.set(out, Matrix(Eigen::MatrixXd::Ones(1, 1)));
  }
};

// Throws what is not a std::exception, as TetGen's library does (an int).
struct ThrowInt : Stage {
  ThrowInt() : Stage("test.throw_int", "Throws an int.") {}
  Output<Matrix> out = output<Matrix>("out", "Never set.");
  void run(Context&) const override { throw 42; }
};

// Writes a small tree into its artifacts and outputs its Path, as stages that produce recordings
// or meshes do; test.read_file consumes it.
struct WriteFile : Stage {
  WriteFile() : Stage("test.write_file", "Writes data/greeting.txt into its artifacts; outputs the directory's Path.") {}
  Output<Path> dir = output<Path>("dir", "artifacts/<id>/data.");
  Param<std::string> text = param("text", "hello", "The file's content.");
  void run(Context& ctx) const override {
    std::filesystem::create_directories(ctx.artifacts() / "data");
    io::write_file_atomic(ctx.artifacts() / "data" / "greeting.txt", ctx.param(text));
    ctx.set(dir, Path(ctx.artifacts() / "data"));
  }
};

struct ReadFile : Stage {
  ReadFile() : Stage("test.read_file", "Reads greeting.txt from the directory its input names.") {}
  Input<Path> dir = input<Path>("dir", "A directory holding greeting.txt.");
  Output<Text> text = output<Text>("text", "The file's content.");
  Param<int> tag = param("tag", 0, "Changes the cache key only.");
  void run(Context& ctx) const override { ctx.set(text, Text(io::read_file(ctx.get(dir)->path / "greeting.txt"))); }
};

struct AllParams : Stage {
  AllParams() : Stage("test.params", "Every parameter type.") {}
  Output<Json> out = output<Json>("out", "The parameters as JSON.");
  Param<int> count = param("count", 10, "An int.").range(1, 100);
  Param<double> rate = param("rate", 0.5, "A float.").range(0, 1).unit("1/s");
  Param<bool> flag = param("flag", false, "A bool.");
  Param<std::string> mode = param("mode", "fast", "An enum.").choices({"fast", "exact"});
  Param<std::vector<double>> weights = param("weights", std::vector<double>{1, 2}, "A list.").range(0, 10);
  Param<std::filesystem::path> file = param("file", std::filesystem::path(), "A path.");
  Param<nlohmann::json> extra = param("extra", nlohmann::json::object(), "A map.");
  Param<std::filesystem::path> config = param("config", std::filesystem::path(), "A file the stage reads.").existing();
  Param<std::vector<std::filesystem::path>> inputs =
      param("inputs", std::vector<std::filesystem::path>{}, "Files the stage reads.").existing();
  void run(Context& ctx) const override {
    ctx.set(out, Json({{"count", ctx.param(count)}, {"rate", ctx.param(rate)}, {"flag", ctx.param(flag)},
                       {"mode", ctx.param(mode)}, {"weights", ctx.param(weights)}, {"file", ctx.param(file).string()},
                       {"extra", ctx.param(extra)}}));
  }
};

struct Allocate : Stage {
  Allocate() : Stage("test.allocate", "Allocates and touches `megabytes` MiB, logs a warning, outputs the count.") {}
  Output<Matrix> out = output<Matrix>("out", "1x1: the MiB allocated.");
  Param<int> megabytes = param("megabytes", 1, "MiB to allocate.").range(1, 65536);
  void run(Context& ctx) const override {
    ctx.log().warn("allocating {} MiB", ctx.param(megabytes));
    std::vector<char> block(static_cast<size_t>(ctx.param(megabytes)) << 20, '\1');
    ctx.set(out, Matrix(Eigen::MatrixXd::Constant(1, 1, block[block.size() / 2] * ctx.param(megabytes))));
  }
};

struct Abort : Stage {
  Abort() : Stage("test.abort", "Aborts the process it runs in (only ever run under limits).") {}
  Output<Matrix> out = output<Matrix>("out", "Never set.");
  void run(Context&) const override { std::abort(); }
};

}  // namespace

std::unique_ptr<HostRegistry> make_test_registry() {
  auto r = std::make_unique<HostRegistry>();
  r->stage<Source>();
  r->stage<Add>();
  r->stage<Concat>();
  r->stage<ToText>();
  r->stage<Fail>();
  r->stage<WaitForCancel>();
  r->stage<Count>();
  r->stage<MakeHandle>();
  r->stage<AllParams>();
  r->stage<LinkArtifact>();
  r->stage<ThrowInt>();
  r->stage<WriteFile>();
  r->stage<ReadFile>();
  r->stage<Allocate>();
  r->stage<Abort>();
  r->stage<Shift>();
  r->stage<MakeTable>();
  r->value_type<Handle>("A test handle.");
  return r;
}

Graph graph_from_text(const HostRegistry& registry, const std::string& yaml, const std::vector<std::string>& overrides) {
  Diagnostics d;
  PipelineDecl decl = parse_pipeline(yaml, "test.yaml", std::filesystem::current_path(), d);
  apply_overrides(decl, overrides, d);
  try {
    Graph g = build_graph(decl, registry);
    if (d.empty()) return g;
  } catch (const ConfigError& e) {
    d.append(e.diagnostics());
  }
  throw ConfigError(d);
}

std::vector<std::string> errors_of(const std::string& yaml, const std::vector<std::string>& overrides) {
  auto registry = make_test_registry();
  try {
    graph_from_text(*registry, yaml, overrides);
  } catch (const ConfigError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics().items()) out.push_back(d.str());
    return out;
  }
  return {};
}

::testing::AssertionResult has_error(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors)
    if (e.find(text) != std::string::npos) return ::testing::AssertionSuccess();
  std::string all;
  for (const auto& e : errors) all += "\n  " + e;
  return ::testing::AssertionFailure() << "no error contains '" << text << "'; errors:" << all;
}

RunReport run_quietly(const Graph& graph, const HostRegistry& registry, const std::filesystem::path& dir, RunOptions options) {
  static std::atomic<int> runs{0};
  options.console = false;
  options.cache_dir = dir / "cache";
  if (options.out_dir.empty()) options.out_dir = dir / ("run-" + std::to_string(runs++));
  return run_graph(graph, registry, options);
}

}  // namespace pipe_test
