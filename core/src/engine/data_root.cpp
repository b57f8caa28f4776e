#include "data_root.h"

#include <fmt/format.h>

#include <cstdlib>
#include <mutex>

namespace pipeline {
inline namespace v0 {

namespace {
constexpr const char* kPrefix = "$data";
constexpr const char* kDefault = "../shared/data";

std::mutex& root_mutex() {
  static std::mutex m;
  return m;
}
std::filesystem::path& chosen_root() {
  static std::filesystem::path root;
  return root;
}
}  // namespace

void set_data_root(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(root_mutex());
  chosen_root() = dir;
}

std::string data_root_origin() {
  std::lock_guard<std::mutex> lock(root_mutex());
  if (!chosen_root().empty()) return "--data";
  const char* env = std::getenv("PIPE_DATA");
  return env && *env ? "PIPE_DATA" : "the default";
}

std::filesystem::path data_root() {
  std::filesystem::path root;
  {
    std::lock_guard<std::mutex> lock(root_mutex());
    root = chosen_root();
  }
  if (root.empty()) {
    const char* env = std::getenv("PIPE_DATA");
    root = env && *env ? env : kDefault;
  }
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
