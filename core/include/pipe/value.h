// Values: the immutable data that flows between stages.
//
// A value type is a C++ class deriving from pipeline::Value that names itself with
// PIPE_VALUE_TYPE("Name"). Ports are type-checked by that name when a graph is validated, so
// two plugins that produce the same type are interchangeable. Values are shared between stages
// as std::shared_ptr<const T> and never modified after a stage sets them.
//
// Every value type registers a Codec so that it can be cached, handed to `pipe exec`, and read
// from Python: matrices as NumPy .npy, tables as CSV, small structured values as JSON. The
// codec carries a format version; a reader accepts the versions it knows and refuses others.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

// Classes shared across shared objects keep default visibility, so that their type identity
// (typeinfo, vtables) is one across the host and every plugin.
#define PIPE_API __attribute__((visibility("default")))

namespace pipeline {
inline namespace v0 {

class PIPE_API Value {
 public:
  virtual ~Value() = default;
  virtual const char* type_name() const = 0;
  // The name ports use to accept any value type.
  static constexpr const char* kTypeName = "Value";
};

using ValuePtr = std::shared_ptr<const Value>;

// Declares the type name inside a class deriving from pipeline::Value:
//   struct Mesh : pipeline::Value { PIPE_VALUE_TYPE("TriangleMesh"); ... };
#define PIPE_VALUE_TYPE(NAME)                     \
  static constexpr const char* kTypeName = NAME; \
  const char* type_name() const override { return kTypeName; }

// How a value type is written to and read from disk.
struct Codec {
  // Format version written now; readers accept min_version..version.
  int version = 1;
  int min_version = 1;
  // File extension without the dot ("npy", "csv", "json", ...), or "" for a directory.
  std::string extension;
  // Writes the value to `path` (a file, or a directory the codec creates when extension is "").
  std::function<void(const Value& value, const std::filesystem::path& path)> write;
  // Reads a value written with format `version` (already checked to be in range).
  std::function<ValuePtr(const std::filesystem::path& path, int version)> read;
};

// What the registry knows about a value type.
struct ValueTypeInfo {
  std::string name;
  std::string doc;
  // Without a codec a type lives in memory only: stages producing it always run, never cached.
  std::optional<Codec> codec;
};

}  // namespace v0
}  // namespace pipeline
