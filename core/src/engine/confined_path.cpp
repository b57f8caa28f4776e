#include "confined_path.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <sys/stat.h>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;

namespace {

// Why `name` cannot stay below a root by its spelling alone; empty if it can.
const char* lexical_problem(const fs::path& name) {
  if (name.empty()) return "is empty";
  if (name.has_root_path()) return "is absolute";
  for (const fs::path& part : name) {
    // An empty part is a trailing separator; '.' and '..' are no names of their own.
    if (part.empty() || part == "." || part == "..") return "has a '.', '..' or empty component";
  }
  return nullptr;
}

Error refusal(const fs::path& root, const fs::path& name, const std::string& why) {
  return Error(fmt::format("refusing to write {}: '{}' {}, which could lead outside {}", (root / name).string(), name.string(), why,
                           root.string()));
}

}  // namespace

fs::path lexically_confined_path(const fs::path& root, const fs::path& name) {
  if (const char* problem = lexical_problem(name)) throw refusal(root, name, problem);
  return root / name;
}

fs::path confined_path(const fs::path& root, const fs::path& name) {
  const fs::path path = lexically_confined_path(root, name);
  // Below the root, every existing component must be a real directory or file: a link is the
  // only way a lexically inner path can lead out. Once a component is absent, so is the rest.
  fs::path prefix = root;
  for (const fs::path& part : name) {
    prefix /= part;
    struct stat st;
    if (::lstat(prefix.c_str(), &st) != 0) break;
    if (S_ISLNK(st.st_mode)) throw refusal(root, name, fmt::format("passes through the symbolic link {}", prefix.string()));
  }
  return path;
}

}  // namespace v0
}  // namespace pipeline
