#include "host_registry.h"

#include "core_types.h"

#include <pipe/vocab/register.h>

#include <fmt/format.h>

#include <set>

namespace pipeline {
inline namespace v0 {
namespace {

// Checks that a stage's declared contract is self-consistent; returns problems, one per line.
std::vector<std::string> check_spec(const StageSpec& spec, const std::string& plugin) {
  std::vector<std::string> problems;
  const auto dot = spec.name.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == spec.name.size())
    problems.push_back(fmt::format("stage name '{}' is not of the form plugin.stage", spec.name));
  else if (plugin != "core" && spec.name.substr(0, dot) != plugin)
    problems.push_back(fmt::format("stage '{}' must be named '{}.<stage>' in plugin '{}'", spec.name, plugin, plugin));
  auto unique = [&](const auto& items, const char* what) {
    std::set<std::string> seen;
    for (const auto& item : items)
      if (!seen.insert(item.name).second)
        problems.push_back(fmt::format("stage '{}' declares {} '{}' twice", spec.name, what, item.name));
  };
  unique(spec.inputs, "input");
  unique(spec.outputs, "output");
  unique(spec.params, "parameter");
  for (const auto& p : spec.params)
    if (p.type == ParamType::Enum && !p.default_value.is_null() &&
        std::find(p.choices.begin(), p.choices.end(), p.default_value.get<std::string>()) == p.choices.end())
      problems.push_back(fmt::format("stage '{}' parameter '{}': default is not one of its choices", spec.name, p.name));
  return problems;
}

}  // namespace

HostRegistry::HostRegistry() {
  plugin_ = "core";
  file_ = "(built in)";
  register_core_types(*this);
  plugin_ = "vocab";
  vocab::register_all(*this);
  plugin_ = "core";
}

void HostRegistry::begin_plugin(std::string name, std::string version, std::string file) {
  plugin_ = std::move(name);
  version_ = std::move(version);
  file_ = std::move(file);
}

void HostRegistry::end_plugin() {
  plugin_ = "core";
  version_ = PIPE_VERSION;
  file_ = "(built in)";
}

void HostRegistry::add_stage(StageFactory factory) {
  std::unique_ptr<Stage> prototype = factory();
  const StageSpec& spec = prototype->spec();
  auto problems = check_spec(spec, plugin_);
  for (auto& p : problems) errors_.push_back(fmt::format("{}: {}", file_, p));
  if (!problems.empty()) return;
  if (auto it = stages_.find(spec.name); it != stages_.end()) {
    errors_.push_back(fmt::format("stage '{}' is registered by both {} and {}; the second is ignored", spec.name,
                                  it->second.file, file_));
    return;
  }
  stages_.emplace(spec.name, StageType{spec, std::move(factory), plugin_, version_, file_});
}

void HostRegistry::add_value_type(ValueTypeInfo info) {
  if (auto it = value_types_.find(info.name); it != value_types_.end()) {
    errors_.push_back(fmt::format("value type '{}' is registered by both {} and {}; the second is ignored", info.name,
                                  it->second.origin, plugin_ == "core" || plugin_ == "vocab" ? plugin_ : file_));
    return;
  }
  std::string name = info.name;
  value_types_.emplace(std::move(name), ValueType{std::move(info), plugin_ == "core" || plugin_ == "vocab" ? plugin_ : file_});
}

const StageType* HostRegistry::stage(const std::string& name) const {
  auto it = stages_.find(name);
  return it == stages_.end() ? nullptr : &it->second;
}

const ValueType* HostRegistry::value_type(const std::string& name) const {
  auto it = value_types_.find(name);
  return it == value_types_.end() ? nullptr : &it->second;
}

std::vector<std::string> HostRegistry::stage_names() const {
  std::vector<std::string> names;
  for (const auto& [name, type] : stages_) names.push_back(name);
  return names;
}

}  // namespace v0
}  // namespace pipeline
