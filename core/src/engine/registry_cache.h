// The registry cache: what each plugin file registers (its name, version, stages, value types,
// implementations and the problems loading it gave), kept on disk so that a command knows every
// plugin without dlopening any, the way GStreamer's registry works.
//
// Where: $XDG_CACHE_HOME/pipe/registry/ (default ~/.cache/pipe/registry/), not the pipe cache
// directory: plugins belong to the installation, not to a project's working directory, and
// `describe` or `exec` have no cache directory. One JSON file per plugin file and host build, named
// by a hash of the plugin's canonical path and the host's SDK build id, so that two pipe builds
// sharing a plugin directory keep separate entries.
//
// When an entry is trusted: its file identity (device, inode, size, mtime and ctime in
// nanoseconds) equals the file's, or, when the identity changed (a copy, a touch), the file's
// content hash (XXH3-128) equals the recorded one. Hashing every plugin at every start would cost
// more than loading the small ones (they are 2 to 65 MB), so the hash is read only on a change.
// The stages' specs (ports, parameters, docs) are kept too, so that `validate`, `graph` and
// `describe` check and print a graph without dlopening any plugin: only a stage that runs needs
// its plugin. They are most of an entry's bytes, so they sit in a file of their own beside it
// (<name>.specs.json, written before the entry), read only by a command that checks a graph, and
// trusted only when it records the entry's file and content hash. This relies on a stage's spec being what its constructor declares, the same in
// every process (docs/writing-a-plugin.md asks it of plugins). A spec that JSON cannot hold
// exactly (a NaN bound) is not kept; its plugin is then loaded for it, as without a cache.
//
// A miss (no entry, another file, an unreadable or corrupt entry) loads the plugin in this process
// into a scratch registry and records what it registered; a plugin that crashes while loading
// crashes this scan as it crashes an eager load. Entries are written to a temporary file and
// renamed, so concurrent writers leave one whole entry; a cache directory that cannot be written
// only costs the next start a rescan.
#pragma once

#include <pipe/spec.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pipeline {
inline namespace v0 {

// What a plugin file is on disk, cheap to read (one stat).
struct FileIdentity {
  uint64_t device = 0, inode = 0, size = 0;
  int64_t mtime_ns = 0, ctime_ns = 0;
  bool operator==(const FileIdentity& other) const;
};

struct RegistryEntry {
  std::string file;  // canonical path
  FileIdentity identity;
  std::string content_hash;
  bool accepted = false;  // the loader accepted its descriptor; otherwise errors[0] says why not
  std::string name, version;
  std::vector<std::string> stages;       // accepted stage names
  std::vector<std::string> value_types;  // value type names it registered
  std::vector<std::string> value_types_without_codec;  // of those, the ones without a codec of their own
  // Whether the specs of `stages` were recorded (each one JSON can hold); they are in
  // `stage_specs` after a scan, else read from `specs_file` by read_stage_specs.
  bool specs_kept = false;
  std::vector<StageSpec> stage_specs;  // in the order of `stages`
  std::string specs_file;              // empty without a cache directory
  std::vector<std::pair<std::string, std::string>> implementations;  // (interface type, name)
  std::vector<std::string> errors;  // what loading it alone printed, one line each
};

// The default directory of entries; empty when neither XDG_CACHE_HOME nor HOME is set (then
// every start scans every plugin).
std::filesystem::path registry_cache_dir();

// How an entry was obtained, for the debug log and the tests.
enum class EntrySource { Cached, CachedAfterHash, Scanned };

// The entry of one plugin file: read from `cache_dir` when it is still valid, else scanned and
// written there. Never throws for a bad cache entry or an unwritable directory.
RegistryEntry registry_entry(const std::filesystem::path& file, const std::filesystem::path& cache_dir, EntrySource* source = nullptr);

// Loads the plugin into a scratch registry and records what it registered.
RegistryEntry scan_plugin(const std::filesystem::path& file);

// The specs of the entry's stages, in the order of `stages`: those it holds, else those of its
// specs file when that records the same plugin file and content hash. Empty when they were not
// kept or the file is missing, corrupt or of another file (the caller then loads the plugin).
std::vector<StageSpec> read_stage_specs(const RegistryEntry& entry);

}  // namespace v0
}  // namespace pipeline
