// The host's side of the Registry: every stage type and value type known to this process, and
// which plugin file each came from.
#pragma once

#include <pipe/registry.h>
#include <pipe/spec.h>

#include <map>
#include <memory>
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
};

class HostRegistry : public Registry {
 public:
  // Built-in value types (core and shared vocabulary) are registered on construction.
  HostRegistry();

  using Registry::stage;
  using Registry::value_type;
  void add_stage(StageFactory factory) override;
  void add_value_type(ValueTypeInfo info) override;

  // Sets who the following registrations come from; problems are collected into errors().
  void begin_plugin(std::string name, std::string version, std::string file);
  void end_plugin();

  const StageType* stage(const std::string& name) const;
  const ValueType* value_type(const std::string& name) const;
  const std::map<std::string, StageType>& stages() const { return stages_; }
  const std::map<std::string, ValueType>& value_types() const { return value_types_; }
  std::vector<std::string> stage_names() const;

  // Registration problems (duplicate names, invalid specs), each one line.
  const std::vector<std::string>& errors() const { return errors_; }
  void add_error(std::string message) { errors_.push_back(std::move(message)); }

 private:
  std::map<std::string, StageType> stages_;
  std::map<std::string, ValueType> value_types_;
  std::vector<std::string> errors_;
  std::string plugin_ = "core", version_ = PIPE_VERSION, file_ = "(built in)";
};

}  // namespace v0
}  // namespace pipeline
