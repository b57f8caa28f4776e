// `pipe plugins` and `pipe describe STAGE`, in the spirit of gst-inspect.
#include "doc_summary.h"
#include "session.h"

#include "engine/diagnostics.h"
#include "engine/isolated_stage.h"

#include <fmt/format.h>

#include <cstdio>

namespace pipeline {
inline namespace v0 {
namespace {

std::string param_constraints(const ParamSpec& p) {
  std::string out;
  if (p.min || p.max)
    out += fmt::format(" range [{}, {}]", p.min ? fmt::format("{}", *p.min) : "-inf", p.max ? fmt::format("{}", *p.max) : "inf");
  if (!p.choices.empty()) out += fmt::format(" choices {{{}}}", fmt::join(p.choices, ", "));
  if (!p.unit.empty()) out += fmt::format(" unit {}", p.unit);
  if (p.must_exist) out += " (must exist)";
  return out;
}

std::string type_text(const ParamSpec& p) {
  return p.type == ParamType::List ? fmt::format("list of {}", to_string(p.element)) : to_string(p.type);
}

void print_describe(const StageType& t, const HostRegistry& registry) {
  const StageSpec& s = t.spec;
  std::printf("%s\n  plugin %s %s (%s)\n\n", s.name.c_str(), t.plugin.c_str(), t.version.c_str(), t.file.c_str());
  std::printf("%s\n", s.doc.c_str());
  std::printf("\nInputs:\n");
  if (s.inputs.empty()) std::printf("  (none)\n");
  for (const auto& p : s.inputs)
    std::printf("  %-22s %-18s %-9s %s\n", p.name.c_str(), p.type.c_str(), p.multiple ? "list" : p.required ? "required" : "optional",
                p.doc.c_str());
  std::printf("\nOutputs:\n");
  if (s.outputs.empty()) std::printf("  (none)\n");
  for (const auto& p : s.outputs) std::printf("  %-22s %-18s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
  std::printf("\nParameters:\n");
  if (s.params.empty()) std::printf("  (none)\n");
  for (const auto& p : s.params) {
    std::printf("  %-22s %-14s default %s%s\n", p.name.c_str(), type_text(p).c_str(),
                p.default_value.is_null() ? "(required)" : p.default_value.dump().c_str(), param_constraints(p).c_str());
    std::printf("  %-22s %s\n", "", p.doc.c_str());
  }
  // Limits belong to a stage in a graph file, not to its type; whether the type can take them does.
  const std::string problem = limits_problem(s, registry);
  std::printf("\nLimits:\n  %s\n", problem.empty() ? "a graph file may give it `limits: {time: 10m, memory: 8G}`; it then runs in a "
                                                     "process of its own (docs/graph-files.md)"
                                                   : ("it cannot take `limits:` (" + problem + ")").c_str());
}

nlohmann::json describe_json(const StageType& t) {
  const StageSpec& s = t.spec;
  auto ports = [](const std::vector<PortSpec>& ps) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : ps) a.push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"required", p.required}, {"list", p.multiple}});
    return a;
  };
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : s.params) {
    nlohmann::json j = {{"name", p.name}, {"type", type_text(p)}, {"default", p.default_value}, {"doc", p.doc}};
    if (p.min) j["min"] = *p.min;
    if (p.max) j["max"] = *p.max;
    if (!p.choices.empty()) j["choices"] = p.choices;
    if (!p.unit.empty()) j["unit"] = p.unit;
    if (p.must_exist) j["must_exist"] = true;
    params.push_back(std::move(j));
  }
  return {{"name", s.name},          {"plugin", t.plugin},         {"version", t.version}, {"file", t.file},
          {"doc", s.doc},            {"inputs", ports(s.inputs)}, {"outputs", ports(s.outputs)}, {"params", params}};
}

}  // namespace

void add_inspect_commands(CLI::App& app, Session& session, int& exit_code) {
  CLI::App* plugins = app.add_subcommand("plugins", "List loaded plugins, their versions and stages, and refused plugins");
  plugins->callback([&session] {
    session.load_all_plugins();
    const auto& set = session.plugins();
    for (const auto& p : set.loaded) {
      std::printf("%s %s  %s\n", p.name.c_str(), p.version.c_str(), p.file.c_str());
      for (const auto& s : p.stages) {
        const StageType* t = session.registry().stage(s);
        std::printf("  %-28s %s\n", s.c_str(), doc_summary(t->spec.doc).c_str());
      }
    }
    if (set.loaded.empty()) std::printf("no plugins loaded\n");
    std::printf("\nvalue types:\n");
    for (const auto& [name, t] : session.registry().value_types())
      std::printf("  %-20s %-6s %s\n", name.c_str(), t.info.codec ? (t.info.codec->extension.empty() ? "dir" : t.info.codec->extension.c_str()) : "memory",
                  t.info.doc.c_str());
    bool heading = false;
    for (const auto& [name, t] : session.registry().value_types())
      for (const std::string& implementation : session.registry().implementation_names(name)) {
        if (!heading) std::printf("\nsaved implementations of interface types:\n");
        heading = true;
        std::printf("  %-28s %s\n", implementation.c_str(), name.c_str());
      }
    if (!set.errors.empty()) {
      std::printf("\nrefused:\n");
      for (const auto& e : set.errors) std::printf("  %s\n", e.c_str());
    }
  });

  auto stage = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* describe = app.add_subcommand("describe", "Show a stage's documentation, ports and parameters");
  describe->add_option("stage", *stage, "Stage type, e.g. glove.simulate")->required();
  describe->add_flag("--json", *json, "Print as JSON");
  describe->callback([&session, &exit_code, stage, json] {
    // The spec the registry cache keeps is all describe prints: no plugin is loaded for it.
    const StageType* t = session.registry().stage_spec(*stage);
    if (!t) {
      std::fprintf(stderr, "pipe: unknown stage type '%s'%s; `pipe plugins` lists them\n", stage->c_str(),
                   did_you_mean(*stage, session.registry().stage_names()).c_str());
      exit_code = kExitConfig;
      return;
    }
    if (*json) std::printf("%s\n", describe_json(*t).dump(2).c_str());
    else print_describe(*t, session.registry());
  });
}

}  // namespace v0
}  // namespace pipeline
