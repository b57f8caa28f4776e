// The contract of a stage: its ports and parameters, as `pipe describe` prints them and as the
// validator checks a graph against before anything runs.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct PortSpec {
  std::string name;
  std::string type;  // a registered value type name; "Value" accepts any type
  std::string doc;
  bool required = true;
  bool multiple = false;  // an input list: `in: {port: [a.x, b.x]}`
};

enum class ParamType { Int, Float, Bool, String, Path, Enum, List, Map };
const char* to_string(ParamType type);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::String;
  ParamType element = ParamType::Float;  // element type of a List
  nlohmann::json default_value;          // null means the parameter is required
  std::optional<double> min, max;        // inclusive range of Int, Float and List elements
  std::vector<std::string> choices;      // allowed values of an Enum
  std::string unit;
  std::string doc;
  bool must_exist = false;               // a Path, or List of Paths, naming input files: checked at validation
};

struct StageSpec {
  std::string name;  // "plugin.stage"
  std::string doc;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;

  const PortSpec* input(const std::string& port) const;
  const PortSpec* output(const std::string& port) const;
  const ParamSpec* param(const std::string& name) const;
};

}  // namespace v0
}  // namespace pipeline
