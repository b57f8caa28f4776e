// Lazy plugin loading: every plugin file in the search path is known from the registry cache
// (registry_cache.h), and a plugin is dlopened only when a lookup names one of its stages, value
// types or implementations (HostRegistry's provider).
//
// The same plugins win and the same lines are printed as when every plugin is loaded in search
// order (load_plugins):
// - the start-up problems come from the entries: refused files, a plugin name found twice (the
//   first file wins), a stage or value type that an earlier plugin (or the core) registers, and
//   the problems each plugin's registration gave when it was scanned;
// - before a plugin is loaded, every earlier plugin that registers one of its names, or the
//   interface type of one of its implementations, is loaded, so the registry refuses the same
//   duplicates as in search order.
// Only problems that depend on a combination of plugins beyond these (an implementation of an
// interface registered by a later plugin, the same implementation class twice) are printed when
// the plugins concerned are loaded.
// An interface type that some plugin implements takes the manifest codec from the start
// (HostRegistry::set_provider), so what is cached and what `pipe exec` reads are as with every
// plugin loaded; reading such a value loads the plugin its manifest names.
// Checking a graph needs no plugin at all: the entries keep the stages' specs, which
// declared_stage gives without loading (HostRegistry::stage_spec).
#pragma once

#include "host_registry.h"
#include "plugin_loader.h"
#include "registry_cache.h"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

class PluginCatalog : public PluginProvider {
 public:
  // What the catalog tells its user: a problem line (each once), a debug line.
  struct Sinks {
    std::function<void(const std::string&)> error;
    std::function<void(const std::string&)> debug;
  };

  // Reads (or rebuilds) the entries of `files`, in load order, and reports the start-up problems.
  // The registry must outlive the catalog; call registry.set_provider(&catalog) to make it lazy.
  PluginCatalog(HostRegistry& registry, std::vector<std::filesystem::path> files, const std::filesystem::path& cache_dir, Sinks sinks);

  void provide_stage(const std::string& name) override;
  void provide_value_type(const std::string& name) override;
  void provide_implementation(const std::string& interface_type, const std::string& name) override;
  void provide_implementations_of(const std::string& interface_type) override;
  bool has_implementations(const std::string& interface_type) const override;
  std::vector<std::string> stage_names() const override;
  const StageType* declared_stage(const std::string& name) override;
  std::optional<bool> declared_value_type(const std::string& name) const override;

  // Loads every plugin file in order, as load_plugins does (`pipe plugins`).
  void load_all();
  // The plugins loaded so far, and every problem line reported so far.
  PluginSet loaded() const;
  const std::vector<RegistryEntry>& entries() const { return entries_; }

 private:
  // The first accepted plugin file, in order, that registers the name; -1 if none does.
  int owner_of(const std::vector<std::string> RegistryEntry::*names, const std::string& name) const;
  void load(size_t index, const std::string& why);  // the caller holds mutex_
  // Whether `earlier` must be loaded before `later` for the registry to refuse what it would
  // refuse in search order: they share a name, or `later` implements a type `earlier` registers.
  bool depends_on(size_t later, size_t earlier) const;
  void report(const std::string& line);

  HostRegistry& registry_;
  std::vector<RegistryEntry> entries_;
  std::vector<bool> active_;  // accepted and not a second file of an earlier plugin's name
  std::vector<bool> loaded_;
  Sinks sinks_;
  PluginSet set_;
  std::set<std::string> reported_;
  std::vector<std::string> reported_lines_;
  std::map<std::string, StageType> declared_;  // declared_stage's answers; a map keeps them in place
  // Recursive: a plugin's registration may look a name up, which asks this catalog again.
  mutable std::recursive_mutex mutex_;
};

}  // namespace v0
}  // namespace pipeline
