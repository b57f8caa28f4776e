#include "params.h"

#include "data_root.h"

#include <pipe/yaml_bounds.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline {
inline namespace v0 {
namespace {

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// `node` as JSON; throws std::invalid_argument naming the line of a key JSON cannot hold.
nlohmann::json untyped(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        throw std::invalid_argument(fmt::format("the key at line {} is {}; map keys are plain names", kv.first.Mark().line + 1,
                                                describe(kv.first)));
      j[kv.first.Scalar()] = untyped(kv.second);
    }
    return j;
  }
  if (node.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& item : node) j.push_back(untyped(item));
    return j;
  }
  if (!node.IsScalar()) return nullptr;
  if (node.Tag() == "!") return node.Scalar();  // quoted: always a string
  int64_t i;
  double d;
  bool b;
  if (YAML::convert<int64_t>::decode(node, i)) return i;
  if (YAML::convert<double>::decode(node, d)) return d;
  if (YAML::convert<bool>::decode(node, b)) return b;
  return node.Scalar();
}

// The value is walked with a budget before it is copied: aliases could make it any size.
std::string bounds_problem(const YAML::Node& node) {
  YAML::Mark at;
  const std::string problem = io::yaml_bounds_problem(node, at);
  if (problem.empty()) return "";
  return at.line >= 0 ? fmt::format("{} (stopped at line {}, column {})", problem, at.line + 1, at.column + 1) : problem;
}

// Converts one scalar or collection to `type`; returns an error text, or "" on success.
std::string convert(ParamType type, const ParamSpec& spec, const YAML::Node& node, const std::filesystem::path& base_dir,
                    nlohmann::json& out) {
  auto in_range = [&](double v) -> std::string {
    if (std::isnan(v)) return "is NaN";
    if (spec.min && v < *spec.min) return fmt::format("{} is below the minimum {}", v, *spec.min);
    if (spec.max && v > *spec.max) return fmt::format("{} is above the maximum {}", v, *spec.max);
    return "";
  };
  switch (type) {
    case ParamType::Int: {
      int64_t v;
      if (!node.IsScalar() || !YAML::convert<int64_t>::decode(node, v)) return fmt::format("expected an integer, got {}", describe(node));
      if (auto e = in_range(static_cast<double>(v)); !e.empty()) return e;
      out = v;
      return "";
    }
    case ParamType::Float: {
      double v;
      if (!node.IsScalar() || !YAML::convert<double>::decode(node, v)) return fmt::format("expected a number, got {}", describe(node));
      if (auto e = in_range(v); !e.empty()) return e;
      out = v;
      return "";
    }
    case ParamType::Bool: {
      bool v;
      if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) return fmt::format("expected true or false, got {}", describe(node));
      out = v;
      return "";
    }
    case ParamType::String:
      if (!node.IsScalar()) return fmt::format("expected a string, got {}", describe(node));
      out = node.Scalar();
      return "";
    case ParamType::Path: {
      if (!node.IsScalar()) return fmt::format("expected a path, got {}", describe(node));
      std::filesystem::path p = node.Scalar();
      if (auto under_data = data_path(node.Scalar())) p = *under_data;
      else if (!p.empty() && p.is_relative() && !base_dir.empty()) p = base_dir / p;
      out = p.empty() ? std::string() : p.lexically_normal().string();
      return "";
    }
    case ParamType::Enum: {
      if (!node.IsScalar()) return fmt::format("expected one of {}, got {}", fmt::join(spec.choices, ", "), describe(node));
      const std::string v = node.Scalar();
      if (std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end())
        return fmt::format("'{}' is not one of {}{}", v, fmt::join(spec.choices, ", "), did_you_mean(v, spec.choices));
      out = v;
      return "";
    }
    case ParamType::List: {
      if (!node.IsSequence()) return fmt::format("expected a list, got {}", describe(node));
      if (auto e = bounds_problem(node); !e.empty()) return e;
      nlohmann::json list = nlohmann::json::array();
      size_t index = 0;
      for (const auto& item : node) {
        nlohmann::json element;
        if (auto e = convert(spec.element, spec, item, base_dir, element); !e.empty()) return fmt::format("element {}: {}", index, e);
        list.push_back(std::move(element));
        ++index;
      }
      out = std::move(list);
      return "";
    }
    case ParamType::Map:
      if (!node.IsMap()) return fmt::format("expected a map, got {}", describe(node));
      if (auto e = bounds_problem(node); !e.empty()) return e;
      try {
        out = untyped(node);
      } catch (const std::invalid_argument& e) {
        return e.what();
      }
      return "";
  }
  return "unknown parameter type";
}

// "" when every non-empty path of a resolved Path or List-of-Path value exists.
std::string missing_path(const nlohmann::json& value) {
  if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i)
      if (auto e = missing_path(value[i]); !e.empty()) return fmt::format("element {}: {}", i, e);
    return "";
  }
  if (!value.is_string() || value.get<std::string>().empty()) return "";
  std::error_code ec;
  if (std::filesystem::exists(value.get<std::string>(), ec)) return "";
  return fmt::format("no such file or directory: {}{}", value.get<std::string>(), data_root_hint(value.get<std::string>()));
}

}  // namespace

nlohmann::json resolve_params(const StageSpec& spec, const std::map<std::string, ParamInput>& given, const Mark& stage_mark,
                              Diagnostics& diagnostics) {
  std::vector<std::string> names;
  for (const auto& p : spec.params) names.push_back(p.name);
  for (const auto& [name, input] : given)
    if (!spec.param(name))
      diagnostics.error(input.mark, fmt::format("stage type '{}' has no parameter '{}'{}", spec.name, name, did_you_mean(name, names)));

  nlohmann::json resolved = nlohmann::json::object();
  for (const auto& p : spec.params) {
    auto it = given.find(p.name);
    if (it == given.end()) {
      if (p.default_value.is_null())
        diagnostics.error(stage_mark, fmt::format("parameter '{}' of '{}' is required ({})", p.name, spec.name, p.doc));
      resolved[p.name] = p.default_value;
      continue;
    }
    nlohmann::json value;
    std::string problem = convert(p.type, p, it->second.value, it->second.base_dir, value);
    if (problem.empty() && p.must_exist) problem = missing_path(value);
    if (!problem.empty()) {
      diagnostics.error(it->second.mark, fmt::format("parameter '{}' ({}): {}", p.name, to_string(p.type), problem));
      resolved[p.name] = p.default_value;
    } else {
      resolved[p.name] = std::move(value);
    }
  }
  return resolved;
}

YAML::Node parse_cli_value(const std::string& text) {
  try {
    YAML::Node node = YAML::Load(text);
    if (node.IsNull()) return YAML::Node(text);
    return node;
  } catch (const YAML::Exception&) {
    return YAML::Node(text);
  }
}

}  // namespace v0
}  // namespace pipeline
