#include "registry_cache.h"

#include "hash.h"
#include "host_registry.h"
#include "plugin_loader.h"
#include "spec_json.h"

#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/plugin.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <optional>
#include <sys/stat.h>

namespace pipeline {
inline namespace v0 {
namespace {

namespace fs = std::filesystem;

// 2: value types without a codec, and whether the stage specs were kept (in the specs file).
constexpr int kFormat = 2;

// An entry records what this host's loader made of the file: another ABI or SDK refuses
// differently, so the host is part of the entry's name and is checked inside it.
const std::string& host_id() {
  static const std::string id = fmt::format("pipe {}; abi {}; {}", PIPE_VERSION, PIPE_ABI_VERSION, PIPE_SDK_BUILD_ID);
  return id;
}

bool identity_of(const fs::path& file, FileIdentity& out) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return false;
  out.device = static_cast<uint64_t>(st.st_dev);
  out.inode = static_cast<uint64_t>(st.st_ino);
  out.size = static_cast<uint64_t>(st.st_size);
  out.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  out.ctime_ns = static_cast<int64_t>(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  return true;
}

nlohmann::json to_json(const RegistryEntry& e) {
  const FileIdentity& id = e.identity;
  return {{"format", kFormat},
          {"host", host_id()},
          {"file", e.file},
          {"identity", {{"device", id.device}, {"inode", id.inode}, {"size", id.size}, {"mtime_ns", id.mtime_ns}, {"ctime_ns", id.ctime_ns}}},
          {"content_hash", e.content_hash},
          {"accepted", e.accepted},
          {"name", e.name},
          {"version", e.version},
          {"stages", e.stages},
          {"value_types", e.value_types},
          {"value_types_without_codec", e.value_types_without_codec},
          {"specs_kept", e.specs_kept},
          {"implementations", e.implementations},
          {"errors", e.errors}};
}

// Throws (nlohmann's type errors) for any missing or mistyped field: the caller then rescans.
RegistryEntry from_json(const nlohmann::json& j) {
  RegistryEntry e;
  if (io::json_integer<int>(j.at("format")) != kFormat || j.at("host").get<std::string>() != host_id())
    throw std::runtime_error("entry of another format or host");
  e.file = j.at("file").get<std::string>();
  const auto& id = j.at("identity");
  e.identity.device = io::json_integer<uint64_t>(id.at("device"));
  e.identity.inode = io::json_integer<uint64_t>(id.at("inode"));
  e.identity.size = io::json_integer<uint64_t>(id.at("size"));
  e.identity.mtime_ns = io::json_integer<int64_t>(id.at("mtime_ns"));
  e.identity.ctime_ns = io::json_integer<int64_t>(id.at("ctime_ns"));
  e.content_hash = j.at("content_hash").get<std::string>();
  e.accepted = j.at("accepted").get<bool>();
  e.name = j.at("name").get<std::string>();
  e.version = j.at("version").get<std::string>();
  e.stages = j.at("stages").get<std::vector<std::string>>();
  e.value_types = j.at("value_types").get<std::vector<std::string>>();
  e.value_types_without_codec = j.at("value_types_without_codec").get<std::vector<std::string>>();
  e.specs_kept = j.at("specs_kept").get<bool>();
  e.implementations = j.at("implementations").get<std::vector<std::pair<std::string, std::string>>>();
  e.errors = j.at("errors").get<std::vector<std::string>>();
  if (!e.accepted && e.errors.empty()) throw std::runtime_error("a refused entry without its reason");
  return e;
}

fs::path entry_path(const fs::path& cache_dir, const fs::path& file) {
  return cache_dir / (hash_hex(file.string() + '\n' + host_id()) + ".json");
}

fs::path specs_path(const fs::path& entry) { return fs::path(entry).replace_extension(".specs.json"); }

// Whose specs they are is part of the file: an entry rewritten after a scan of other bytes must
// not meet the specs of the old ones.
nlohmann::json specs_json(const RegistryEntry& e) {
  nlohmann::json specs = nlohmann::json::array();
  for (const StageSpec& spec : e.stage_specs) specs.push_back(*spec_to_json(spec));  // scan_plugin kept only those it can write
  return {{"format", kFormat}, {"host", host_id()}, {"file", e.file}, {"content_hash", e.content_hash}, {"stage_specs", std::move(specs)}};
}

}  // namespace

bool FileIdentity::operator==(const FileIdentity& o) const {
  return device == o.device && inode == o.inode && size == o.size && mtime_ns == o.mtime_ns && ctime_ns == o.ctime_ns;
}

fs::path registry_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "pipe" / "registry";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "pipe" / "registry";
  return {};
}

RegistryEntry scan_plugin(const fs::path& file) {
  HostRegistry scratch;
  PluginSet set;
  RegistryEntry e;
  e.file = file.string();
  e.accepted = load_plugin_file(scratch, file, set);
  e.errors = set.errors;
  if (!e.accepted) return e;
  e.name = set.loaded.at(0).name;
  e.version = set.loaded.at(0).version;
  e.stages = set.loaded.at(0).stages;
  for (const auto& [name, type] : scratch.value_types()) {
    if (type.origin == e.file) {
      e.value_types.push_back(name);
      if (!type.info.codec) e.value_types_without_codec.push_back(name);
    }
    for (const std::string& implementation : scratch.implementation_names(name)) e.implementations.emplace_back(name, implementation);
  }
  for (const std::string& stage : e.stages) {
    const StageType* type = scratch.stage(stage);
    if (!type || !spec_to_json(type->spec)) {
      e.stage_specs.clear();  // this plugin's stages are then checked with the plugin loaded
      break;
    }
    e.stage_specs.push_back(type->spec);
  }
  e.specs_kept = e.stage_specs.size() == e.stages.size();
  return e;
}

std::vector<StageSpec> read_stage_specs(const RegistryEntry& entry) {
  if (!entry.specs_kept) return {};
  if (!entry.stage_specs.empty() || entry.specs_file.empty()) return entry.stage_specs;
  try {
    const nlohmann::json j = io::read_json(entry.specs_file);
    if (io::json_integer<int>(j.at("format")) != kFormat || j.at("host").get<std::string>() != host_id() ||
        j.at("file").get<std::string>() != entry.file || j.at("content_hash").get<std::string>() != entry.content_hash)
      return {};
    std::vector<StageSpec> specs;
    for (const auto& spec : j.at("stage_specs")) specs.push_back(spec_from_json(spec));
    if (specs.size() != entry.stages.size()) return {};
    for (size_t i = 0; i < specs.size(); ++i)
      if (specs[i].name != entry.stages[i]) return {};
    return specs;
  } catch (const std::exception&) {
    return {};  // missing or corrupt: the plugin is loaded instead, and its next scan rewrites the file
  }
}

RegistryEntry registry_entry(const fs::path& file, const fs::path& cache_dir, EntrySource* source) {
  auto report = [&](EntrySource s) {
    if (source) *source = s;
  };
  FileIdentity identity;
  if (!identity_of(file, identity) || cache_dir.empty()) {
    report(EntrySource::Scanned);
    return scan_plugin(file);  // no cache: the loader says what is wrong with the file
  }
  const fs::path path = entry_path(cache_dir, file);
  std::optional<RegistryEntry> cached;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) try {
      cached = from_json(io::read_json(path));
      if (cached->file != file.string()) cached.reset();
    } catch (const std::exception&) {
      cached.reset();  // corrupt or foreign: rebuilt below
    }
  if (cached) cached->specs_file = specs_path(path).string();
  if (cached && cached->identity == identity) {
    report(EntrySource::Cached);
    return *cached;
  }
  std::string content_hash;
  try {
    content_hash = hash_path(file);
  } catch (const std::exception&) {
    report(EntrySource::Scanned);
    return scan_plugin(file);  // unreadable: the loader's message names the file
  }
  RegistryEntry entry;
  if (cached && cached->content_hash == content_hash) {
    report(EntrySource::CachedAfterHash);
    entry = std::move(*cached);
  } else {
    report(EntrySource::Scanned);
    entry = scan_plugin(file);
  }
  entry.identity = identity;
  entry.content_hash = content_hash;
  entry.specs_file = specs_path(path).string();
  try {
    // The specs first: an entry is never written ahead of the specs it says were kept.
    if (entry.specs_kept && !entry.stage_specs.empty()) io::write_file_atomic(entry.specs_file, specs_json(entry).dump(1));
    io::write_file_atomic(path, to_json(entry).dump(1));
  } catch (const std::exception&) {
    // A read-only cache only costs the next start this scan again.
  }
  return entry;
}

}  // namespace v0
}  // namespace pipeline
