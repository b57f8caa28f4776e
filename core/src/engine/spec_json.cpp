#include "spec_json.h"

#include <stdexcept>

namespace pipeline {
inline namespace v0 {
namespace {

constexpr ParamType kParamTypes[] = {ParamType::Int,  ParamType::Float, ParamType::Bool, ParamType::String,
                                     ParamType::Path, ParamType::Enum,  ParamType::List, ParamType::Map};

ParamType param_type(const std::string& name) {
  for (ParamType t : kParamTypes)
    if (name == to_string(t)) return t;
  throw std::runtime_error("unknown parameter type '" + name + "'");
}

nlohmann::json ports_json(const std::vector<PortSpec>& ports) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : ports) out.push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"required", p.required}, {"multiple", p.multiple}});
  return out;
}

std::vector<PortSpec> ports_from(const nlohmann::json& j) {
  std::vector<PortSpec> out;
  for (const auto& p : j)
    out.push_back({p.at("name").get<std::string>(), p.at("type").get<std::string>(), p.at("doc").get<std::string>(),
                   p.at("required").get<bool>(), p.at("multiple").get<bool>()});
  return out;
}

nlohmann::json param_json(const ParamSpec& p) {
  nlohmann::json j = {{"name", p.name},   {"type", to_string(p.type)}, {"element", to_string(p.element)},
                      {"default", p.default_value}, {"choices", p.choices},       {"unit", p.unit},
                      {"doc", p.doc},     {"must_exist", p.must_exist}};
  j["min"] = p.min ? nlohmann::json(*p.min) : nlohmann::json();
  j["max"] = p.max ? nlohmann::json(*p.max) : nlohmann::json();
  return j;
}

ParamSpec param_from(const nlohmann::json& j) {
  ParamSpec p;
  p.name = j.at("name").get<std::string>();
  p.type = param_type(j.at("type").get<std::string>());
  p.element = param_type(j.at("element").get<std::string>());
  p.default_value = j.at("default");
  if (!j.at("min").is_null()) p.min = j.at("min").get<double>();
  if (!j.at("max").is_null()) p.max = j.at("max").get<double>();
  p.choices = j.at("choices").get<std::vector<std::string>>();
  p.unit = j.at("unit").get<std::string>();
  p.doc = j.at("doc").get<std::string>();
  p.must_exist = j.at("must_exist").get<bool>();
  return p;
}

}  // namespace

std::optional<nlohmann::json> spec_to_json(const StageSpec& spec) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : spec.params) params.push_back(param_json(p));
  nlohmann::json j = {{"name", spec.name}, {"doc", spec.doc}, {"inputs", ports_json(spec.inputs)}, {"outputs", ports_json(spec.outputs)},
                      {"params", std::move(params)}};
  // What is read back must be what the plugin declared: NaN and infinities do not survive text
  // (NaN also compares unequal to itself, so it fails here too).
  if (nlohmann::json::parse(j.dump()) != j) return std::nullopt;
  return j;
}

StageSpec spec_from_json(const nlohmann::json& j) {
  StageSpec s;
  s.name = j.at("name").get<std::string>();
  s.doc = j.at("doc").get<std::string>();
  s.inputs = ports_from(j.at("inputs"));
  s.outputs = ports_from(j.at("outputs"));
  for (const auto& p : j.at("params")) s.params.push_back(param_from(p));
  return s;
}

}  // namespace v0
}  // namespace pipeline
