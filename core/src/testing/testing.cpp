#include <pipe/testing.h>

#include "engine/execute.h"
#include "engine/params.h"
#include "engine/value_files.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <random>

namespace pipeline {
inline namespace v0 {
namespace testing {

StageResult run_stage(const Stage& stage, const Inputs& inputs, const nlohmann::json& params, uint64_t seed,
                      const std::filesystem::path& artifacts) {
  const StageSpec& spec = stage.spec();
  Diagnostics diagnostics;
  std::map<std::string, ParamInput> given;
  if (!params.is_object() && !params.is_null()) throw Error("parameters must be a JSON object");
  if (params.is_object())
    for (auto it = params.begin(); it != params.end(); ++it)
      given[it.key()] = ParamInput{YAML::Load(it.value().dump()), Mark{"params." + it.key()}, std::filesystem::current_path()};
  const nlohmann::json resolved = resolve_params(spec, given, Mark{spec.name}, diagnostics);

  StageInvocation inv;
  inv.stage = &stage;
  inv.id = spec.name;
  inv.params = &resolved;
  inv.seed = seed;
  inv.threads = 1;
  inv.inputs.resize(spec.inputs.size());
  for (const auto& [port, values] : inputs) {
    const PortSpec* in = spec.input(port);
    if (!in) {
      diagnostics.error(Mark{"inputs"}, fmt::format("'{}' has no input '{}'", spec.name, port));
      continue;
    }
    if (values.size() > 1 && !in->multiple) diagnostics.error(Mark{"inputs"}, fmt::format("input '{}' takes one value", port));
    for (const auto& v : values)
      if (v && in->type != Value::kTypeName && in->type != v->type_name())
        diagnostics.error(Mark{"inputs"}, fmt::format("input '{}' takes a {}, got a {}", port, in->type, v->type_name()));
    inv.inputs[static_cast<size_t>(in - spec.inputs.data())] = values;
  }
  for (size_t p = 0; p < spec.inputs.size(); ++p)
    if (spec.inputs[p].required && inv.inputs[p].empty())
      diagnostics.error(Mark{"inputs"}, fmt::format("required input '{}' is missing", spec.inputs[p].name));
  if (!diagnostics.empty()) throw Error(diagnostics.str());

  inv.sinks.push_back(std::make_shared<spdlog::sinks::stderr_sink_mt>());
  inv.level = spdlog::level::warn;
  inv.artifacts = artifacts.empty() ? std::filesystem::temp_directory_path() /
                                          fmt::format("pipe-artifacts-{}", std::random_device()())
                                    : artifacts;
  StageOutcome outcome = execute_stage(inv);
  StageResult result;
  for (size_t o = 0; o < spec.outputs.size(); ++o) result.outputs[spec.outputs[o].name] = outcome.outputs[o];
  result.warnings = std::move(outcome.warnings);
  return result;
}

namespace {

ValuePtr round_trip_with(const HostRegistry& registry, const Value& value, const std::filesystem::path& dir) {
  const ValueType* type = registry.value_type(value.type_name());
  if (!type || !type->info.codec) throw Error(fmt::format("value type '{}' has no codec", value.type_name()));
  const std::filesystem::path payload = dir / payload_name("value", *type->info.codec);
  write_value(value, *type, payload);
  return read_value(payload, value.type_name(), registry);
}

}  // namespace

ValuePtr round_trip(const Value& value, const std::filesystem::path& dir) {
  static const HostRegistry registry;  // the core and vocabulary types
  return round_trip_with(registry, value, dir);
}

ValuePtr round_trip(const Value& value, const std::filesystem::path& dir, const std::string& plugin,
                    const std::function<void(Registry&)>& registrations) {
  HostRegistry registry;
  registry.begin_plugin(plugin, "test", "(" + plugin + ", registered by the test)");
  registrations(registry);
  registry.end_plugin();
  if (!registry.errors().empty()) throw Error(fmt::format("{}", fmt::join(registry.errors(), "; ")));
  return round_trip_with(registry, value, dir);
}

}  // namespace testing
}  // namespace v0
}  // namespace pipeline
