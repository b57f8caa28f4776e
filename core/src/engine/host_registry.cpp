#include "host_registry.h"

#include "core_types.h"
#include "implementation_codec.h"

#include <pipe/vocab/register.h>

#include <fmt/format.h>

#include <mutex>
#include <optional>
#include <set>

namespace pipeline {
inline namespace v0 {
namespace {

// Stage and implementation names are "plugin.name", so that a file naming one says where it lives.
std::optional<std::string> qualified_name_problem(const std::string& name, const std::string& plugin, const char* what) {
  const auto dot = name.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == name.size())
    return fmt::format("{} name '{}' is not of the form plugin.{}", what, name, what);
  if (plugin != "core" && name.substr(0, dot) != plugin)
    return fmt::format("{} '{}' must be named '{}.<{}>' in plugin '{}'", what, name, plugin, what, plugin);
  return std::nullopt;
}

// Checks that a stage's declared contract is self-consistent; returns problems, one per line.
std::vector<std::string> check_spec(const StageSpec& spec, const std::string& plugin) {
  std::vector<std::string> problems;
  if (auto problem = qualified_name_problem(spec.name, plugin, "stage")) problems.push_back(*problem);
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
  std::unique_lock lock(mutex_);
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
  std::unique_lock lock(mutex_);
  if (auto it = value_types_.find(info.name); it != value_types_.end()) {
    errors_.push_back(fmt::format("value type '{}' is registered by both {} and {}; the second is ignored", info.name,
                                  it->second.origin, plugin_ == "core" || plugin_ == "vocab" ? plugin_ : file_));
    return;
  }
  std::string name = info.name;
  auto added = value_types_.emplace(name, ValueType{std::move(info), plugin_ == "core" || plugin_ == "vocab" ? plugin_ : file_});
  adopt_implementations(name, added.first->second);
}

const StageType* HostRegistry::find_stage(const std::string& name) const {
  std::shared_lock lock(mutex_);
  auto it = stages_.find(name);
  return it == stages_.end() ? nullptr : &it->second;
}

const ValueType* HostRegistry::find_value_type(const std::string& name) const {
  std::shared_lock lock(mutex_);
  auto it = value_types_.find(name);
  return it == value_types_.end() ? nullptr : &it->second;
}

const StageType* HostRegistry::stage(const std::string& name) const {
  if (const StageType* found = find_stage(name); found || !provider_) return found;
  provider_->provide_stage(name);
  return find_stage(name);
}

const ValueType* HostRegistry::value_type(const std::string& name) const {
  const ValueType* found = find_value_type(name);
  if (!provider_) return found;
  if (!found) {
    provider_->provide_value_type(name);
    found = find_value_type(name);
  }
  return found;
}

const StageType* HostRegistry::stage_spec(const std::string& name) const {
  if (const StageType* found = find_stage(name); found || !provider_) return found;
  if (const StageType* declared = provider_->declared_stage(name)) return declared;
  return stage(name);  // no spec kept: loaded, as without a registry cache
}

HostRegistry::TypeFacts HostRegistry::value_type_facts(const std::string& name) const {
  if (const ValueType* found = find_value_type(name)) return {true, found->info.codec.has_value()};
  if (!provider_) return {};
  const std::optional<bool> own_codec = provider_->declared_value_type(name);
  if (!own_codec) return {};
  // An interface type takes the manifest codec once any plugin implements it (adopt_implementations).
  return {true, *own_codec || provider_->has_implementations(name)};
}

void HostRegistry::set_provider(PluginProvider* provider) {
  std::unique_lock lock(mutex_);
  provider_ = provider;
  for (auto& [name, type] : value_types_) adopt_implementations(name, type);
}

// An interface is saveable (cached, passed to `pipe exec`) once any plugin registers an
// implementation of it. When the provider knows of one, the interface takes the manifest codec
// now, as it would with every plugin loaded; reading a value then looks its implementation up
// by name, which loads that plugin, and writing one finds the implementation of its class, whose
// plugin made the value.
void HostRegistry::adopt_implementations(const std::string& name, ValueType& type) {
  if (!provider_ || type.info.codec || !provider_->has_implementations(name)) return;
  type.implemented = true;
  type.info.codec = implementation_codec(*this, name);
}

void HostRegistry::add_implementation(ImplementationInfo info) {
  auto refuse = [&](const std::string& why) {
    errors_.push_back(fmt::format("{}: implementation '{}' of '{}': {}", file_, info.name, info.interface_type, why));
  };
  std::unique_lock lock(mutex_);
  if (auto problem = qualified_name_problem(info.name, plugin_, "implementation")) return refuse(*problem);
  auto type = value_types_.find(info.interface_type);
  if (type == value_types_.end()) return refuse("no such value type");
  if (type->second.info.codec && !type->second.implemented)
    return refuse("the type has its own codec; only types registered without one take implementations");
  if (!info.codec.extension.empty()) return refuse("its codec must write a directory (extension \"\")");
  if (!info.codec.write || !info.codec.read) return refuse("its codec lacks a write or a read function");
  if (info.codec.min_version < 1 || info.codec.min_version > info.codec.version)
    return refuse(fmt::format("codec versions {} to {} are not a range of positive numbers", info.codec.min_version, info.codec.version));
  for (const Implementation& other : implementations_)
    if (other.info.name == info.name || other.info.type == info.type)
      return refuse(fmt::format("{} already registers {}", other.file, other.info.name == info.name ? "that name" : "that class"));
  if (!type->second.implemented) {
    type->second.implemented = true;
    type->second.info.codec = implementation_codec(*this, info.interface_type);
  }
  implementations_.push_back(Implementation{std::move(info), plugin_, version_, file_});
}

const Implementation* HostRegistry::find_loaded_implementation(const std::string& interface_type, const std::string& name) const {
  std::shared_lock lock(mutex_);
  for (const Implementation& i : implementations_)
    if (i.info.interface_type == interface_type && i.info.name == name) return &i;
  return nullptr;
}

const Implementation* HostRegistry::find_implementation(const std::string& interface_type, const std::string& name) const {
  if (const Implementation* found = find_loaded_implementation(interface_type, name); found || !provider_) return found;
  provider_->provide_implementation(interface_type, name);
  return find_loaded_implementation(interface_type, name);
}

// A value's class was compiled into a loaded plugin, so no plugin needs loading to find its codec.
const Implementation* HostRegistry::implementation_of(const Value& value) const {
  std::shared_lock lock(mutex_);
  const std::type_index type = typeid(value);
  for (const Implementation& i : implementations_)
    if (i.info.type == type && i.info.interface_type == value.type_name()) return &i;
  return nullptr;
}

std::vector<std::string> HostRegistry::implementation_names(const std::string& interface_type) const {
  if (provider_) provider_->provide_implementations_of(interface_type);
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const Implementation& i : implementations_)
    if (i.info.interface_type == interface_type) names.push_back(i.info.name);
  return names;
}

bool HostRegistry::can_write(const Value& value) const {
  const ValueType* type = value_type(value.type_name());
  if (!type || !type->info.codec) return false;
  return !type->implemented || implementation_of(value) != nullptr;
}

std::vector<std::string> HostRegistry::stage_names() const {
  std::set<std::string> names;
  if (provider_)
    for (auto& name : provider_->stage_names()) names.insert(std::move(name));
  std::shared_lock lock(mutex_);
  for (const auto& [name, type] : stages_) names.insert(name);
  return {names.begin(), names.end()};
}

}  // namespace v0
}  // namespace pipeline
