// Registry: where a plugin's registration function adds its stages and value types.
#pragma once

#include <pipe/stage.h>
#include <pipe/value.h>

#include <functional>
#include <memory>
#include <string>

namespace pipeline {
inline namespace v0 {

using StageFactory = std::function<std::unique_ptr<Stage>()>;

class PIPE_API Registry {
 public:
  virtual ~Registry() = default;

  // Registers stage class S (default-constructible); its name comes from its spec.
  template <class S>
  void stage() {
    add_stage([] { return std::unique_ptr<Stage>(new S()); });
  }

  // Registers value type T with the codec that writes and reads it.
  template <class T>
  void value_type(std::string doc, Codec codec) {
    add_value_type(ValueTypeInfo{T::kTypeName, std::move(doc), std::move(codec)});
  }
  // Registers a value type that lives in memory only (an interface such as a planning term).
  // Stages that output it are never cached.
  template <class T>
  void value_type(std::string doc) {
    add_value_type(ValueTypeInfo{T::kTypeName, std::move(doc), std::nullopt});
  }

  virtual void add_stage(StageFactory factory) = 0;
  virtual void add_value_type(ValueTypeInfo info) = 0;
};

}  // namespace v0
}  // namespace pipeline
