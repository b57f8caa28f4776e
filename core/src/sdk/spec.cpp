#include <pipe/spec.h>

#include <algorithm>

namespace pipeline {
inline namespace v0 {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Int: return "int";
    case ParamType::Float: return "float";
    case ParamType::Bool: return "bool";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::Enum: return "enum";
    case ParamType::List: return "list";
    case ParamType::Map: return "map";
  }
  return "?";
}

namespace {
template <class T>
const T* find_named(const std::vector<T>& items, const std::string& name) {
  auto it = std::find_if(items.begin(), items.end(), [&](const T& item) { return item.name == name; });
  return it == items.end() ? nullptr : &*it;
}
}  // namespace

const PortSpec* StageSpec::input(const std::string& port) const { return find_named(inputs, port); }
const PortSpec* StageSpec::output(const std::string& port) const { return find_named(outputs, port); }
const ParamSpec* StageSpec::param(const std::string& name) const { return find_named(params, name); }

}  // namespace v0
}  // namespace pipeline
