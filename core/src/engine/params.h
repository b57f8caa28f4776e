// Parameter values: converted from YAML (graph files, --set, -p) to their JSON form with the
// type, range and choices the stage declared, defaults filled in.
#pragma once

#include "diagnostics.h"

#include <pipe/spec.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <string>

namespace pipeline {
inline namespace v0 {

struct ParamInput {
  YAML::Node value;
  Mark mark;
  std::filesystem::path base_dir;  // relative path parameters resolve against this
};

// All parameters of `spec` as a JSON object in declaration order of the spec; errors (unknown
// names with a suggestion, wrong types, out of range, missing required) go to `diagnostics`.
nlohmann::json resolve_params(const StageSpec& spec, const std::map<std::string, ParamInput>& given, const Mark& stage_mark,
                              Diagnostics& diagnostics);

// Parses "a=1"-style command-line values: YAML scalars or flow collections ("[1, 2]").
YAML::Node parse_cli_value(const std::string& text);

}  // namespace v0
}  // namespace pipeline
