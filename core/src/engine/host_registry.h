// The host's side of the Registry: every stage type and value type known to this process, and
// which plugin file each came from. With a provider (the plugin catalog), a lookup of a name no
// loaded plugin registered first asks the provider to load the plugin that registers it, so a
// command dlopens only the plugins it uses.
#pragma once

#include <pipe/registry.h>
#include <pipe/spec.h>

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct StageType {
  StageSpec spec;
  StageFactory factory;
  std::string plugin;   // plugin name, "core" for built-ins
  std::string version;  // plugin version
  std::string file;     // the shared object it came from
};

struct ValueType {
  ValueTypeInfo info;
  std::string origin;  // "core", "vocab" or the plugin's file
  // An interface whose codec is the manifest codec (implementation_codec.h): its values are
  // written by the codec of their implementing class.
  bool implemented = false;
};

struct Implementation {
  ImplementationInfo info;
  std::string plugin, version, file;  // who registered it
};

// Loads, on demand, the plugin that registers a name; a name no plugin registers is no error here
// (the lookup then finds nothing, as without a provider).
class PluginProvider {
 public:
  virtual ~PluginProvider() = default;
  virtual void provide_stage(const std::string& name) = 0;
  virtual void provide_value_type(const std::string& name) = 0;
  virtual void provide_implementation(const std::string& interface_type, const std::string& name) = 0;
  // Every implementation of the interface, for messages that list them.
  virtual void provide_implementations_of(const std::string& interface_type) = 0;
  // Whether any plugin, loaded or not, registers an implementation of the interface.
  virtual bool has_implementations(const std::string& interface_type) const = 0;
  // The stages of every plugin, loaded or not, for "did you mean".
  virtual std::vector<std::string> stage_names() const = 0;
  // The stage as a plugin not loaded yet declared it (registry_cache.h): its spec, plugin,
  // version and file, and no factory; nullptr when no such plugin registers it or its spec was
  // not kept. Loads nothing; the pointer stays valid while the provider lives.
  virtual const StageType* declared_stage(const std::string& name) = 0;
  // Whether a plugin not loaded yet registers the value type, and then whether the type has a
  // codec of its own. Loads nothing.
  virtual std::optional<bool> declared_value_type(const std::string& name) const = 0;
};

class HostRegistry : public Registry {
 public:
  // Built-in value types (core and shared vocabulary) are registered on construction.
  HostRegistry();
  // The interfaces' codecs refer to this registry: it stays where it was made.
  HostRegistry(const HostRegistry&) = delete;
  HostRegistry& operator=(const HostRegistry&) = delete;

  using Registry::stage;
  using Registry::value_type;
  void add_stage(StageFactory factory) override;
  void add_value_type(ValueTypeInfo info) override;
  void add_implementation(ImplementationInfo info) override;

  // Sets who the following registrations come from; problems are collected into errors().
  // Registrations come from one plugin at a time (the provider serialises its loads).
  void begin_plugin(std::string name, std::string version, std::string file);
  void end_plugin();

  // Lookups may load a plugin through the provider; they are safe from several threads, and what
  // they return stays valid while the registry lives.
  void set_provider(PluginProvider* provider);
  const StageType* stage(const std::string& name) const;
  const ValueType* value_type(const std::string& name) const;
  // What the loaded plugins registered (everything once the provider loaded all of them).
  const std::map<std::string, StageType>& stages() const { return stages_; }
  const std::map<std::string, ValueType>& value_types() const { return value_types_; }
  // Loaded and, with a provider, not yet loaded stages.
  std::vector<std::string> stage_names() const;

  // For checking a graph, not running it: the stage's spec and origin, as stage() gives them but
  // from the provider's record when its plugin is not loaded, so that nothing is dlopened. Its
  // factory may be empty: only stage() gives a stage that can be made.
  const StageType* stage_spec(const std::string& name) const;
  // Whether the value type is registered, by the core or by any plugin loaded or not, and
  // whether its values have a codec (as value_type(name)->info.codec says once it is loaded).
  // Loads nothing.
  struct TypeFacts {
    bool known = false;
    bool codec = false;
  };
  TypeFacts value_type_facts(const std::string& name) const;

  // The implementation of `interface_type` registered under `name`, or of the value's class.
  const Implementation* find_implementation(const std::string& interface_type, const std::string& name) const;
  const Implementation* implementation_of(const Value& value) const;
  std::vector<std::string> implementation_names(const std::string& interface_type) const;
  // Whether a codec writes this value: its type has one and, for an interface, its class is a
  // registered implementation.
  bool can_write(const Value& value) const;

  // Registration problems (duplicate names, invalid specs), each one line.
  const std::vector<std::string>& errors() const { return errors_; }
  void add_error(std::string message) { errors_.push_back(std::move(message)); }

 private:
  void adopt_implementations(const std::string& name, ValueType& type);  // the caller owns mutex_
  const StageType* find_stage(const std::string& name) const;
  const ValueType* find_value_type(const std::string& name) const;
  const Implementation* find_loaded_implementation(const std::string& interface_type, const std::string& name) const;

  // Lookups share the lock; registrations, which a lookup in another thread may trigger, own it.
  mutable std::shared_mutex mutex_;
  PluginProvider* provider_ = nullptr;
  std::map<std::string, StageType> stages_;
  std::map<std::string, ValueType> value_types_;
  std::deque<Implementation> implementations_;  // a deque: loading more keeps references valid
  std::vector<std::string> errors_;
  std::string plugin_ = "core", version_ = PIPE_VERSION, file_ = "(built in)";
};

}  // namespace v0
}  // namespace pipeline
