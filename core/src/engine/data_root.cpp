#include "data_root.h"

#include <fmt/format.h>

#include <cstdlib>
#include <utility>

namespace pipeline {
inline namespace v0 {

namespace {
constexpr const char* kPrefix = "$data";

// Set once by the command line, before any graph file is read.
std::filesystem::path& chosen_root() {
  static std::filesystem::path root;
  return root;
}

// The root as given, and where it came from.
std::pair<std::filesystem::path, std::string> given_root() {
  if (!chosen_root().empty()) return {chosen_root(), "--data"};
  if (const char* env = std::getenv("PIPE_DATA"); env && *env) return {env, "PIPE_DATA"};
  return {"../shared/data", "the default"};
}
}  // namespace

void set_data_root(const std::filesystem::path& dir) { chosen_root() = dir; }

std::string data_root_origin() { return given_root().second; }

std::filesystem::path data_root() {
  const std::filesystem::path root = given_root().first;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(root, ec);
  return (ec ? root : absolute).lexically_normal();
}

std::optional<std::filesystem::path> data_path(const std::string& value) {
  const std::string prefix = kPrefix;
  if (value == prefix) return data_root();
  if (value.compare(0, prefix.size() + 1, prefix + "/") != 0) return std::nullopt;
  return (data_root() / value.substr(prefix.size() + 1)).lexically_normal();
}

std::string data_root_hint(const std::filesystem::path& missing) {
  const std::filesystem::path root = data_root();
  const std::filesystem::path relative = missing.lexically_normal().lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return "";
  return fmt::format(" ($data is {}, from {}; pass pipe --data DIR or set PIPE_DATA to the folder that holds '{}', see data/README.md)",
                     root.string(), data_root_origin(), relative.string());
}

}  // namespace v0
}  // namespace pipeline
