// The content-addressed stage cache under .pipe/cache/ (like make, Bazel or DVC).
//
// An entry is keyed by everything that produced it: stage type, plugin version, resolved
// parameters (with the content of files that path parameters name), the hashes of the input
// values, the seed, and the output codecs' format versions. It holds each output's payload,
// the stage's artifacts and a manifest with every payload's hash. Entries are written into a
// temporary directory and renamed into place, so a crash never leaves half an entry; an entry
// whose payload no longer matches its hash is removed and recomputed, never used.
#pragma once

#include "host_registry.h"

#include <pipe/value.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct CachedOutputs {
  std::vector<ValuePtr> values;     // per output port
  std::vector<std::string> hashes;  // per output port
  std::filesystem::path artifacts;  // the entry's artifact directory (may not exist)
  std::filesystem::path entry;
};

struct CacheEntryInfo {
  std::string key;
  std::string stage_type;
  std::string created;
  uintmax_t bytes = 0;
};

class Cache {
 public:
  explicit Cache(std::filesystem::path root);
  const std::filesystem::path& root() const { return root_; }

  static std::string key_of(const nlohmann::json& components);

  // The entry for `key`, or nothing (with the reason in `why`: absent, or corrupt and removed).
  std::optional<CachedOutputs> load(const std::string& key, const StageSpec& spec, const HostRegistry& registry, std::string& why);

  // Stores the outputs and a copy of `artifacts` (if it exists); returns the payload hashes.
  std::vector<std::string> store(const std::string& key, const nlohmann::json& components, const StageSpec& spec,
                                 const std::vector<ValuePtr>& values, const HostRegistry& registry,
                                 const std::filesystem::path& artifacts);

  // What the last run of (pipeline, stage id) was keyed on, for --explain.
  void remember(const std::string& pipeline, const std::string& stage_id, const std::string& key, const nlohmann::json& components);
  std::optional<nlohmann::json> previous(const std::string& pipeline, const std::string& stage_id) const;

  std::vector<CacheEntryInfo> list() const;
  // Removes entries no pipeline's last run uses, and leftovers of interrupted writes.
  size_t gc();
  size_t clear();

 private:
  std::filesystem::path entry_dir(const std::string& key) const;
  std::filesystem::path root_;
};

// Explains in one line how `now` differs from `before` (component paths that changed).
std::string explain_difference(const nlohmann::json& before, const nlohmann::json& now);

// Copies a directory tree, hard-linking files where the file system allows.
void link_or_copy_tree(const std::filesystem::path& from, const std::filesystem::path& to);
// The same for one file, or a tree when `from` is a directory.
void link_or_copy(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace v0
}  // namespace pipeline
