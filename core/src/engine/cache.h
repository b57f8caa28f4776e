// The content-addressed stage cache under .pipe/cache/ (like make, Bazel or DVC).
//
// An entry is keyed by everything that produced it: stage type, plugin version, resolved
// parameters (with the content of files that path parameters name), the hashes of the input
// values, the seed, and the output codecs' format versions. It holds each output's payload,
// the stage's artifacts and a manifest with every payload's hash. Entries are written into a
// temporary directory and renamed into place, so a crash never leaves half an entry; an entry
// whose payload no longer matches its hash is removed and recomputed, never used.
//
// Entries are only ever copied out (file_copy.h), never linked, so no run can edit one. A Path
// output that names something in the stage's artifact directory is stored relative to it: the
// artifacts are part of the entry, and a hit points the value into the new run's copy, so it
// never depends on the run directory that first produced it. The root holds a CACHEDIR.TAG
// (bford.ca/cachedir) from its first write; `gc`, `clear` and `verify` refuse a directory without
// one. Stages that keep caches of their own (TetGen's meshes) keep them in `stages/<name>/`,
// which the engine passes as $PIPE_STAGE_CACHE_DIR; `gc` and `clear` remove it.
#pragma once

#include "host_registry.h"

#include <pipe/value.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct CachedOutputs {
  std::vector<ValuePtr> values;     // per output port
  std::vector<std::string> hashes;  // per output port
  std::vector<bool> relocated;      // per output port: a Path pointed into the new run's artifacts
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
  // Path outputs stored relative to the artifacts are resolved against `artifacts`, where the
  // caller restores the entry's artifacts.
  std::optional<CachedOutputs> load(const std::string& key, const StageSpec& spec, const HostRegistry& registry,
                                    const std::filesystem::path& artifacts, std::string& why);

  // Stores the outputs and a copy of `artifacts` (if it exists); returns the entry as a hit on it
  // would (with `values` as given).
  CachedOutputs store(const std::string& key, const nlohmann::json& components, const StageSpec& spec,
                                 const std::vector<ValuePtr>& values, const HostRegistry& registry,
                                 const std::filesystem::path& artifacts);

  // What the last run of (pipeline, stage id) was keyed on, for --explain.
  void remember(const std::string& pipeline, const std::string& stage_id, const std::string& key, const nlohmann::json& components);
  std::optional<nlohmann::json> previous(const std::string& pipeline, const std::string& stage_id) const;

  std::vector<CacheEntryInfo> list() const;
  // Removes entries no pipeline's last run uses, stages' own caches, and leftovers of interrupted writes.
  size_t gc();
  size_t clear();
  // Every entry whose manifest is unreadable or whose payloads or artifacts no longer match
  // their recorded hashes, with the reason.
  std::vector<std::pair<std::string, std::string>> verify() const;

  // Where stages keep caches of their own.
  std::filesystem::path stage_caches() const { return root_ / "stages"; }
  // For the cache's own temporary files, on its file system.
  std::filesystem::path scratch() const { return root_ / "tmp"; }

 private:
  // Throws pipeline::Error unless root_ is absent or holds the tag this cache writes.
  void require_pipe_cache(const char* verb) const;
  void tag();
  void make_root();  // the scratch directory (and so the root) and the tag
  // Makes the root, its tag and the scratch directory, once per Cache: checking them for every
  // store was a sixth of storing a small entry.
  void prepare();
  std::once_flag prepared_;
  std::filesystem::path entry_dir(const std::string& key) const;
  std::filesystem::path root_;
};

// Explains in one line how `now` differs from `before` (component paths that changed).
std::string explain_difference(const nlohmann::json& before, const nlohmann::json& now);

}  // namespace v0
}  // namespace pipeline
