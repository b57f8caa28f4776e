#include "plugin_catalog.h"

#include <fmt/format.h>

#include <algorithm>

namespace pipeline {
inline namespace v0 {
namespace {

namespace fs = std::filesystem;

bool shares(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (const auto& x : a)
    if (std::find(b.begin(), b.end(), x) != b.end()) return true;
  return false;
}

const char* source_name(EntrySource source) {
  switch (source) {
    case EntrySource::Cached: return "cached";
    case EntrySource::CachedAfterHash: return "cached (file identity changed, content the same)";
    case EntrySource::Scanned: return "scanned (no valid cache entry)";
  }
  return "?";
}

}  // namespace

PluginCatalog::PluginCatalog(HostRegistry& registry, std::vector<fs::path> files, const fs::path& cache_dir, Sinks sinks)
    : registry_(registry), sinks_(std::move(sinks)) {
  for (const auto& file : files) {
    EntrySource source = EntrySource::Scanned;
    entries_.push_back(registry_entry(file, cache_dir, &source));
    if (sinks_.debug) sinks_.debug(fmt::format("registry cache: {} {}", file.string(), source_name(source)));
  }
  active_.assign(entries_.size(), false);
  loaded_.assign(entries_.size(), false);
  std::map<std::string, size_t> first_of_name;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const RegistryEntry& e = entries_[i];
    if (!e.accepted) {
      for (const auto& line : e.errors) report(line);
      continue;
    }
    if (auto first = first_of_name.find(e.name); first != first_of_name.end()) {
      report(fmt::format("plugin '{}' is in both {} and {}; the second is ignored", e.name, entries_[first->second].file, e.file));
      continue;
    }
    first_of_name.emplace(e.name, i);
    active_[i] = true;
    for (const auto& line : e.errors) report(line);
    for (const auto& stage : e.stages)
      if (int owner = owner_of(&RegistryEntry::stages, stage); owner != static_cast<int>(i))
        report(fmt::format("stage '{}' is registered by both {} and {}; the second is ignored", stage, entries_[owner].file, e.file));
    for (const auto& type : e.value_types)
      if (int owner = owner_of(&RegistryEntry::value_types, type); owner != static_cast<int>(i))
        report(fmt::format("value type '{}' is registered by both {} and {}; the second is ignored", type, entries_[owner].file, e.file));
  }
}

int PluginCatalog::owner_of(const std::vector<std::string> RegistryEntry::*names, const std::string& name) const {
  for (size_t i = 0; i < entries_.size(); ++i) {
    const auto& list = entries_[i].*names;
    if (active_[i] && std::find(list.begin(), list.end(), name) != list.end()) return static_cast<int>(i);
  }
  return -1;
}

bool PluginCatalog::depends_on(size_t later, size_t earlier) const {
  const RegistryEntry& l = entries_[later];
  const RegistryEntry& e = entries_[earlier];
  if (shares(l.stages, e.stages) || shares(l.value_types, e.value_types)) return true;
  for (const auto& [interface_type, name] : l.implementations) {
    if (std::find(e.value_types.begin(), e.value_types.end(), interface_type) != e.value_types.end()) return true;
    for (const auto& other : e.implementations)
      if (other.second == name) return true;
  }
  return false;
}

void PluginCatalog::load(size_t index, const std::string& why) {
  if (loaded_[index]) return;
  loaded_[index] = true;
  for (size_t earlier = 0; earlier < index; ++earlier)
    if (active_[earlier] && depends_on(index, earlier))
      load(earlier, fmt::format("before plugin '{}', which registers a name it registers", entries_[index].name));
  if (sinks_.debug)
    sinks_.debug(fmt::format("dlopen {} (plugin '{}' {}) for {}", entries_[index].file, entries_[index].name, entries_[index].version, why));
  const size_t before = set_.errors.size();
  load_plugin_file(registry_, entries_[index].file, set_);
  for (size_t i = before; i < set_.errors.size(); ++i) report(set_.errors[i]);
}

void PluginCatalog::provide_stage(const std::string& name) {
  std::lock_guard lock(mutex_);
  if (int owner = owner_of(&RegistryEntry::stages, name); owner >= 0) load(static_cast<size_t>(owner), fmt::format("stage '{}'", name));
}

void PluginCatalog::provide_value_type(const std::string& name) {
  std::lock_guard lock(mutex_);
  if (int owner = owner_of(&RegistryEntry::value_types, name); owner >= 0)
    load(static_cast<size_t>(owner), fmt::format("value type '{}'", name));
}

void PluginCatalog::provide_implementation(const std::string& interface_type, const std::string& name) {
  std::lock_guard lock(mutex_);
  const std::pair<std::string, std::string> wanted{interface_type, name};
  for (size_t i = 0; i < entries_.size(); ++i)
    if (active_[i] && std::find(entries_[i].implementations.begin(), entries_[i].implementations.end(), wanted) !=
                          entries_[i].implementations.end())
      return load(i, fmt::format("implementation '{}' of {}", name, interface_type));
}

void PluginCatalog::provide_implementations_of(const std::string& interface_type) {
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < entries_.size(); ++i)
    for (const auto& [type, name] : entries_[i].implementations)
      if (active_[i] && type == interface_type) load(i, fmt::format("the implementations of {}", interface_type));
}

bool PluginCatalog::has_implementations(const std::string& interface_type) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    for (const auto& [type, name] : entries_[i].implementations)
      if (active_[i] && type == interface_type) return true;
  return false;
}

std::vector<std::string> PluginCatalog::stage_names() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < entries_.size(); ++i)
    if (active_[i]) names.insert(names.end(), entries_[i].stages.begin(), entries_[i].stages.end());
  return names;
}

const StageType* PluginCatalog::declared_stage(const std::string& name) {
  std::lock_guard lock(mutex_);
  const int owner = owner_of(&RegistryEntry::stages, name);
  if (owner < 0 || loaded_[static_cast<size_t>(owner)]) return nullptr;  // a loaded plugin's stages are in the registry
  if (auto it = declared_.find(name); it != declared_.end()) return &it->second;
  RegistryEntry& e = entries_[static_cast<size_t>(owner)];
  if (e.stage_specs.empty()) e.stage_specs = read_stage_specs(e);  // read when a command first needs them
  if (e.stage_specs.empty()) return nullptr;
  const size_t index = static_cast<size_t>(std::find(e.stages.begin(), e.stages.end(), name) - e.stages.begin());
  return &declared_.emplace(name, StageType{e.stage_specs.at(index), {}, e.name, e.version, e.file}).first->second;
}

std::optional<bool> PluginCatalog::declared_value_type(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const int owner = owner_of(&RegistryEntry::value_types, name);
  if (owner < 0 || loaded_[static_cast<size_t>(owner)]) return std::nullopt;
  const auto& without = entries_[static_cast<size_t>(owner)].value_types_without_codec;
  return std::find(without.begin(), without.end(), name) == without.end();
}

void PluginCatalog::load_all() {
  std::lock_guard lock(mutex_);
  // Refused files and second copies of a plugin are not loaded again: their lines were reported
  // from their entries at start.
  for (size_t i = 0; i < entries_.size(); ++i)
    if (active_[i]) load(i, "every plugin");
}

PluginSet PluginCatalog::loaded() const {
  std::lock_guard lock(mutex_);
  PluginSet out;
  out.loaded = set_.loaded;
  out.errors = reported_lines_;
  return out;
}

void PluginCatalog::report(const std::string& line) {
  if (!reported_.insert(line).second) return;
  reported_lines_.push_back(line);
  if (sinks_.error) sinks_.error(line);
}

}  // namespace v0
}  // namespace pipeline
