// Registry: where a plugin's registration function adds its stages and value types.
#pragma once

#include <pipe/stage.h>
#include <pipe/value.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <typeindex>

namespace pipeline {
inline namespace v0 {

using StageFactory = std::function<std::unique_ptr<Stage>()>;

// One implementation of an interface value type (a value type registered without a codec, such
// as TopDownTerm), with the codec that writes and reads its own files.
struct ImplementationInfo {
  std::string interface_type;  // the interface's type name
  std::string name;            // "plugin.name", written into the manifest
  std::type_index type;        // the implementing class
  Codec codec;                 // a directory codec (extension "")
};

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
  // Registers a value type that lives in memory only (an interface such as a planning term)
  // until a plugin registers a saveable implementation of it (below). Stages that output an
  // in-memory value are never cached.
  template <class T>
  void value_type(std::string doc) {
    add_value_type(ValueTypeInfo{T::kTypeName, std::move(doc), std::nullopt});
  }

  // Registers how values of class T, a plugin's implementation of interface I (a value type
  // registered without a codec), are saved: `codec` writes and reads a directory, and pipe writes
  // beside its files a manifest.json naming `name` ("plugin.name") and the codec's version, so
  // that a reader finds the loaded plugin that reads them back. Once an interface has an
  // implementation, its values can be cached and passed to `pipe exec`; values of other
  // implementing classes still live in memory only.
  template <class I, class T>
  void implementation(std::string name, Codec codec) {
    static_assert(std::is_base_of_v<Value, I> && std::is_base_of_v<I, T>, "T must implement the value type I");
    add_implementation(ImplementationInfo{I::kTypeName, std::move(name), typeid(T), std::move(codec)});
  }

  virtual void add_stage(StageFactory factory) = 0;
  virtual void add_value_type(ValueTypeInfo info) = 0;
  virtual void add_implementation(ImplementationInfo info) = 0;
};

}  // namespace v0
}  // namespace pipeline
