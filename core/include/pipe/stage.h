// Stage: one step of a pipeline. A stage declares its name, documentation, typed ports and
// parameters as members, and implements run():
//
//   struct Scale : pipeline::Stage {
//     Scale() : Stage("example.scale", "Multiplies a matrix by a factor.") {}
//     pipeline::Input<pipeline::Matrix> x = input<pipeline::Matrix>("x", "Matrix to scale.");
//     pipeline::Output<pipeline::Matrix> y = output<pipeline::Matrix>("y", "The scaled matrix.");
//     pipeline::Param<double> factor = param("factor", 2.0, "Multiplier.").range(-10, 10);
//     void run(pipeline::Context& ctx) const override {
//       ctx.set(y, pipeline::Matrix{ctx.get(x)->data * ctx.param(factor)});
//     }
//   };
//
// The engine makes one instance per graph node; run() is called once per pipeline run and must
// take everything it needs from the context (inputs, parameters, the seeded RNG), so that
// results do not depend on scheduling.
#pragma once

#include <pipe/spec.h>
#include <pipe/value.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

class Context;

// Handles returned by Stage::input/output/param; they index into the stage's spec.
template <class T>
struct Input {
  size_t index = 0;
};
template <class T>
struct InputList {
  size_t index = 0;
};
template <class T>
struct Output {
  size_t index = 0;
};
template <class T>
struct Param {
  size_t index = 0;
};

// Which ParamType a C++ parameter type maps to.
template <class T>
struct ParamTraits;
template <>
struct ParamTraits<int64_t> {
  static constexpr ParamType type = ParamType::Int;
};
template <>
struct ParamTraits<int> {
  static constexpr ParamType type = ParamType::Int;
};
template <>
struct ParamTraits<double> {
  static constexpr ParamType type = ParamType::Float;
};
template <>
struct ParamTraits<bool> {
  static constexpr ParamType type = ParamType::Bool;
};
template <>
struct ParamTraits<std::string> {
  static constexpr ParamType type = ParamType::String;
};
template <>
struct ParamTraits<std::filesystem::path> {
  static constexpr ParamType type = ParamType::Path;
};
template <>
struct ParamTraits<nlohmann::json> {
  static constexpr ParamType type = ParamType::Map;
};
template <class E>
struct ParamTraits<std::vector<E>> {
  static constexpr ParamType type = ParamType::List;
  static constexpr ParamType element = ParamTraits<E>::type;
};

// Refines a parameter declaration; converts to the Param<T> handle.
template <class T>
class ParamBuilder {
 public:
  ParamBuilder(std::vector<ParamSpec>& params, size_t index) : params_(&params), index_(index) {}
  ParamBuilder& range(double min, double max) {
    spec().min = min;
    spec().max = max;
    return *this;
  }
  ParamBuilder& min(double min) {
    spec().min = min;
    return *this;
  }
  ParamBuilder& max(double max) {
    spec().max = max;
    return *this;
  }
  ParamBuilder& unit(std::string unit) {
    spec().unit = std::move(unit);
    return *this;
  }
  // Makes a string parameter an enum of these values.
  ParamBuilder& choices(std::vector<std::string> values) {
    spec().type = ParamType::Enum;
    spec().choices = std::move(values);
    return *this;
  }
  // A path (or list of paths) the stage reads: validation reports one that does not exist, so a
  // graph naming a missing file fails before any stage runs.
  ParamBuilder& existing() {
    spec().must_exist = true;
    return *this;
  }
  // The parameter has no default and must be given in the graph.
  ParamBuilder& required() {
    spec().default_value = nullptr;
    return *this;
  }
  operator Param<T>() const { return Param<T>{index_}; }

 private:
  ParamSpec& spec() { return (*params_)[index_]; }
  std::vector<ParamSpec>* params_;
  size_t index_;
};

class PIPE_API Stage {
 public:
  Stage(std::string name, std::string doc) {
    spec_.name = std::move(name);
    spec_.doc = std::move(doc);
  }
  virtual ~Stage() = default;
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;

  virtual void run(Context& ctx) const = 0;

  const StageSpec& spec() const { return spec_; }

 protected:
  template <class T>
  Input<T> input(std::string name, std::string doc) {
    spec_.inputs.push_back({std::move(name), T::kTypeName, std::move(doc), true, false});
    return Input<T>{spec_.inputs.size() - 1};
  }
  template <class T>
  Input<T> optional_input(std::string name, std::string doc) {
    spec_.inputs.push_back({std::move(name), T::kTypeName, std::move(doc), false, false});
    return Input<T>{spec_.inputs.size() - 1};
  }
  // Any number of values of one type (zero or more), in the order the graph lists them.
  template <class T>
  InputList<T> input_list(std::string name, std::string doc) {
    spec_.inputs.push_back({std::move(name), T::kTypeName, std::move(doc), false, true});
    return InputList<T>{spec_.inputs.size() - 1};
  }
  template <class T>
  Output<T> output(std::string name, std::string doc) {
    spec_.outputs.push_back({std::move(name), T::kTypeName, std::move(doc), true, false});
    return Output<T>{spec_.outputs.size() - 1};
  }
  template <class T>
  ParamBuilder<T> param(std::string name, T default_value, std::string doc) {
    ParamSpec p;
    p.name = std::move(name);
    p.type = ParamTraits<T>::type;
    if constexpr (ParamTraits<T>::type == ParamType::List) p.element = ParamTraits<T>::element;
    if constexpr (std::is_same_v<T, std::filesystem::path>) {
      p.default_value = default_value.string();
    } else {
      p.default_value = default_value;
    }
    p.doc = std::move(doc);
    spec_.params.push_back(std::move(p));
    return ParamBuilder<T>(spec_.params, spec_.params.size() - 1);
  }
  // A string literal default is a std::string parameter.
  ParamBuilder<std::string> param(std::string name, const char* default_value, std::string doc) {
    return param<std::string>(std::move(name), std::string(default_value), std::move(doc));
  }

 private:
  StageSpec spec_;
};

}  // namespace v0
}  // namespace pipeline
