// `pipe exec STAGE -p key=value -i port=FILE -o port=FILE`: one stage on serialized values,
// how a plugin author tries a stage alone.
#include "session.h"

#include "engine/diagnostics.h"
#include "engine/execute.h"
#include "engine/params.h"
#include "engine/value_files.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <cstdio>
#include <thread>

namespace pipeline {
inline namespace v0 {
namespace {

struct ExecArgs {
  std::string stage;
  std::vector<std::string> params, inputs, outputs;
  uint64_t seed = 0;
  std::string artifacts = "artifacts";
  unsigned threads = 0;  // 0: the machine's cores
};

bool split(const std::string& text, std::string& key, std::string& value) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  key = text.substr(0, eq);
  value = text.substr(eq + 1);
  return true;
}

}  // namespace

void add_exec_command(CLI::App& app, Session& session, int& exit_code) {
  auto a = std::make_shared<ExecArgs>();
  CLI::App* exec = app.add_subcommand("exec", "Run one stage on values read from files, writing its outputs to files");
  exec->add_option("stage", a->stage, "Stage type, e.g. grammar.load")->required();
  exec->add_option("-p,--param", a->params, "Parameter key=value (repeatable)")->type_name("K=V");
  exec->add_option("-i,--input", a->inputs, "Input port=FILE (repeat a list port for several values)")->type_name("PORT=FILE");
  exec->add_option("-o,--output", a->outputs, "Output port=FILE (repeatable)")->type_name("PORT=FILE");
  exec->add_option("--seed", a->seed, "Seed of the stage's RNG")->capture_default_str();
  exec->add_option("--artifacts", a->artifacts, "Directory for the stage's plots and reports")->capture_default_str();
  exec->add_option("-j,--threads", a->threads, "Threads the stage may use (ctx.threads(); default: the number of cores)")
      ->check(CLI::PositiveNumber);
  exec->callback([&session, &exit_code, a] {
    HostRegistry& registry = session.registry();
    const StageType* type = registry.stage(a->stage);
    if (!type) {
      std::fprintf(stderr, "pipe exec: unknown stage type '%s'%s\n", a->stage.c_str(), did_you_mean(a->stage, registry.stage_names()).c_str());
      exit_code = kExitConfig;
      return;
    }
    const StageSpec& spec = type->spec;
    Diagnostics d;
    std::map<std::string, ParamInput> given;
    for (const auto& p : a->params) {
      std::string k, v;
      if (!split(p, k, v)) d.error(Mark{"-p " + p}, "expected key=value");
      else given[k] = ParamInput{parse_cli_value(v), Mark{"-p " + p}, std::filesystem::current_path()};
    }
    const nlohmann::json params = resolve_params(spec, given, Mark{"pipe exec " + a->stage}, d);

    std::vector<std::vector<ValuePtr>> inputs(spec.inputs.size());
    std::vector<std::string> input_names;
    for (const auto& p : spec.inputs) input_names.push_back(p.name);
    std::vector<std::pair<size_t, std::string>> input_files;
    for (const auto& i : a->inputs) {
      std::string port, file;
      if (!split(i, port, file)) {
        d.error(Mark{"-i " + i}, "expected port=FILE");
        continue;
      }
      const PortSpec* in = spec.input(port);
      if (!in) d.error(Mark{"-i " + i}, fmt::format("'{}' has no input '{}'{}", spec.name, port, did_you_mean(port, input_names)));
      else input_files.emplace_back(static_cast<size_t>(in - spec.inputs.data()), file);
    }
    std::vector<std::pair<size_t, std::string>> output_files;
    std::vector<std::string> output_names;
    for (const auto& p : spec.outputs) output_names.push_back(p.name);
    for (const auto& o : a->outputs) {
      std::string port, file;
      if (!split(o, port, file)) {
        d.error(Mark{"-o " + o}, "expected port=FILE");
        continue;
      }
      const PortSpec* out = spec.output(port);
      if (!out) d.error(Mark{"-o " + o}, fmt::format("'{}' has no output '{}'{}", spec.name, port, did_you_mean(port, output_names)));
      else output_files.emplace_back(static_cast<size_t>(out - spec.outputs.data()), file);
    }
    for (size_t p = 0; p < spec.inputs.size(); ++p) {
      bool given_port = false;
      for (const auto& [index, file] : input_files) given_port |= index == p;
      if (spec.inputs[p].required && !given_port)
        d.error(Mark{"pipe exec " + a->stage}, fmt::format("required input '{}' ({}) is missing: -i {}=FILE", spec.inputs[p].name,
                                                          spec.inputs[p].type, spec.inputs[p].name));
    }
    if (!d.empty()) {
      std::fputs(d.str().c_str(), stderr);
      exit_code = kExitConfig;
      return;
    }
    try {
      for (const auto& [index, file] : input_files) inputs[index].push_back(read_value(file, spec.inputs[index].type, registry));
      StageInvocation inv;
      inv.stage = nullptr;
      auto stage = type->factory();
      inv.stage = stage.get();
      inv.id = spec.name;
      inv.params = &params;
      inv.inputs = std::move(inputs);
      inv.seed = a->seed;
      inv.threads = a->threads ? a->threads : std::max(1u, std::thread::hardware_concurrency());
      auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
      console->set_pattern("[%n] %^%l%$: %v");
      inv.sinks.push_back(console);
      inv.level = session.quiet ? spdlog::level::warn : spdlog::level::info;
      inv.artifacts = a->artifacts;
      StageOutcome outcome = execute_stage(inv);
      for (const auto& [index, file] : output_files) {
        const ValueType* t = registry.value_type(outcome.outputs[index]->type_name());
        write_value(*outcome.outputs[index], *t, file);
      }
      for (size_t o = 0; o < spec.outputs.size(); ++o) {
        bool saved = false;
        for (const auto& [index, file] : output_files) saved |= index == o;
        if (!saved && !session.quiet)
          std::fprintf(stderr, "pipe exec: output '%s' not saved (add -o %s=FILE)\n", spec.outputs[o].name.c_str(), spec.outputs[o].name.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pipe exec: %s failed: %s\n", spec.name.c_str(), e.what());
      exit_code = kExitFailure;
    }
  });
}

}  // namespace v0
}  // namespace pipeline
