#include "cache.h"

#include "confined_path.h"
#include "file_copy.h"
#include "hash.h"
#include "value_files.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/types.h>

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <set>
#include <unistd.h>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;

Cache::Cache(fs::path root) : root_(std::move(root)) {}

std::string Cache::key_of(const nlohmann::json& components) { return hash_hex(components.dump()); }

fs::path Cache::entry_dir(const std::string& key) const { return root_ / "objects" / key.substr(0, 2) / key; }

// Why the entry in `dir` no longer holds what its manifest recorded; empty if it does.
static std::string mismatch(const fs::path& dir, const nlohmann::json& manifest) {
  for (const auto& [port, m] : manifest.at("outputs").items()) {
    const fs::path payload = dir / m.at("file").get<std::string>();
    if (!fs::exists(payload)) return fmt::format("output '{}' is missing", port);
    if (hash_path(payload) != m.at("hash").get<std::string>()) return fmt::format("output '{}' does not match its recorded hash", port);
  }
  if (manifest.contains("artifacts")) {
    if (!fs::exists(dir / "artifacts")) return "artifacts are missing";
    if (hash_path(dir / "artifacts") != manifest["artifacts"].get<std::string>()) return "artifacts do not match their recorded hash";
  }
  return "";
}

std::optional<CachedOutputs> Cache::load(const std::string& key, const StageSpec& spec, const HostRegistry& registry,
                                         const fs::path& artifacts, std::string& why) {
  const fs::path dir = entry_dir(key);
  const fs::path manifest_path = dir / "manifest.json";
  if (!fs::exists(manifest_path)) {
    why = "no cache entry";
    return std::nullopt;
  }
  try {
    const auto manifest = io::read_json(manifest_path);
    if (const std::string bad = mismatch(dir, manifest); !bad.empty()) throw Error(bad);
    CachedOutputs out;
    out.entry = dir;
    out.artifacts = dir / "artifacts";
    for (const auto& port : spec.outputs) {
      const auto& m = manifest.at("outputs").at(port.name);
      ValuePtr value = read_value(dir / m.at("file").get<std::string>(), port.type, registry);
      const bool relocated = m.contains("artifact");
      if (relocated) value = std::make_shared<const Path>(artifacts / m["artifact"].get<std::string>());
      out.values.push_back(std::move(value));
      out.hashes.push_back(m.at("hash").get<std::string>());
      out.relocated.push_back(relocated);
    }
    return out;
  } catch (const std::exception& e) {
    why = fmt::format("corrupt cache entry {} ({}); removed, recomputing", dir.string(), e.what());
    std::error_code ec;
    fs::remove_all(dir, ec);
    return std::nullopt;
  }
}

// Where `value`, if it is a Path into `artifacts`, lies relative to it.
static std::optional<std::string> inside_artifacts(const Value& value, const fs::path& artifacts) {
  const auto* p = dynamic_cast<const Path*>(&value);
  if (!p || artifacts.empty()) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(artifacts, ec);
  const fs::path target = fs::weakly_canonical(p->path, ec);
  if (ec) return std::nullopt;
  const fs::path rel = target.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..") return std::nullopt;
  return rel.generic_string();
}

static const char* kTagName = "CACHEDIR.TAG";
static const char* kTag =
    "Signature: 8a477f597d28d172789f06886806bc55\n"
    "# This file is a cache directory tag created by pipe (the stage cache).\n"
    "# For information about cache directory tags, see https://bford.ca/cachedir/\n";

void Cache::tag() {
  if (!fs::exists(root_ / kTagName)) io::write_file_atomic(root_ / kTagName, kTag);
}

void Cache::require_pipe_cache(const char* verb) const {
  std::error_code ec;
  if (!fs::exists(root_, ec)) return;
  bool ours = false;
  try {
    ours = io::read_file(root_ / kTagName).find("created by pipe") != std::string::npos;
  } catch (const std::exception&) {
  }
  if (!ours)
    throw Error(fmt::format("{} is not a pipe cache (it has no {} written by pipe); refusing to {} it", root_.string(), kTagName, verb));
}

static std::string now_text() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void Cache::make_root() {
  fs::create_directories(scratch());
  tag();
}

void Cache::prepare() {
  std::call_once(prepared_, [this] { make_root(); });
}

CachedOutputs Cache::store(const std::string& key, const nlohmann::json& components, const StageSpec& spec,
                           const std::vector<ValuePtr>& values, const HostRegistry& registry, const fs::path& artifacts) {
  static std::atomic<uint64_t> counter{0};
  prepare();
  const fs::path tmp = scratch() / fmt::format("{}.{}.{}", key, static_cast<long>(::getpid()), counter.fetch_add(1));
  if (std::error_code ec; !fs::create_directory(tmp, ec)) {  // the cache was removed during the run
    make_root();
    fs::create_directories(tmp);
  }
  try {
    nlohmann::json manifest = {{"key", key}, {"stage", spec.name}, {"created", now_text()}, {"components", components}};
    CachedOutputs out;
    out.values = values;
    for (size_t i = 0; i < spec.outputs.size(); ++i) {
      const ValueType* type = registry.value_type(values[i]->type_name());
      const std::string file = payload_name(spec.outputs[i].name, *type->info.codec);
      // Stored relative, a Path into the artifacts hashes the same whichever run directory made it,
      // so its consumers' keys do not change when it reruns elsewhere.
      const auto rel = inside_artifacts(*values[i], artifacts);
      const Path relative(rel.value_or(""));
      // tmp is this store's alone until it is renamed into place: files go in under their names.
      write_value_unpublished(rel ? static_cast<const Value&>(relative) : *values[i], *type, tmp / file);
      out.hashes.push_back(hash_path(tmp / file));
      out.relocated.push_back(rel.has_value());
      auto& m = manifest["outputs"][spec.outputs[i].name];
      m = {{"file", file}, {"type", type->info.name}, {"hash", out.hashes.back()}};
      if (rel) m["artifact"] = *rel;
    }
    if (!artifacts.empty() && fs::exists(artifacts)) {
      clone_tree(artifacts, tmp / "artifacts", scratch());
      manifest["artifacts"] = hash_path(tmp / "artifacts");
    }
    write_unpublished_file(tmp / "manifest.json", manifest.dump(2) + "\n");
    out.entry = entry_dir(key);
    out.artifacts = out.entry / "artifacts";
    fs::create_directories(out.entry.parent_path());
    std::error_code ec;
    fs::rename(tmp, out.entry, ec);
    if (ec) fs::remove_all(tmp);  // another run stored the same entry first
    return out;
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

static fs::path index_file(const fs::path& root, const std::string& pipeline, const std::string& stage_id) {
  return confined_path(root / "index", std::filesystem::path(pipeline) / (stage_id + ".json"));
}

// The index entry in `file`, if there is a readable one.
static std::optional<nlohmann::json> read_index(const fs::path& file) {
  if (!fs::exists(file)) return std::nullopt;
  try {
    return io::read_json(file);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void Cache::remember(const std::string& pipeline, const std::string& stage_id, const std::string& key, const nlohmann::json& components) {
  const nlohmann::json entry = {{"key", key}, {"components", components}};
  const fs::path file = index_file(root_, pipeline, stage_id);
  // A rerun with nothing changed finds what it would write: reading it is cheaper than
  // rewriting and renaming it for every stage.
  if (read_index(file) == entry) return;
  prepare();
  io::write_json(file, entry);
}

std::optional<nlohmann::json> Cache::previous(const std::string& pipeline, const std::string& stage_id) const {
  return read_index(index_file(root_, pipeline, stage_id));
}

// Bytes of the regular files under `dir`, not following links; unreadable parts count nothing.
static uintmax_t tree_bytes(const fs::path& dir) {
  uintmax_t total = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (std::error_code e; !it->is_symlink(e) && it->is_regular_file(e)) {
      const uintmax_t bytes = it->file_size(e);
      if (!e) total += bytes;
    }
  return total;
}

// What lies in objects/<shard>/<key>/: entry directories, and anything else (a stray file, a
// link, a shard that is not a directory), which is no entry.
struct ObjectScan {
  std::vector<fs::path> entries, strays;
};

static ObjectScan scan_objects(const fs::path& objects) {
  ObjectScan scan;
  std::error_code ec;
  auto is_real_directory = [](const fs::path& p) {
    std::error_code e;
    return fs::is_directory(fs::symlink_status(p, e));
  };
  for (auto shard = fs::directory_iterator(objects, ec); !ec && shard != fs::directory_iterator(); shard.increment(ec)) {
    if (!is_real_directory(shard->path())) {
      scan.strays.push_back(shard->path());
      continue;
    }
    std::error_code inner;
    for (auto entry = fs::directory_iterator(shard->path(), inner); !inner && entry != fs::directory_iterator(); entry.increment(inner))
      (is_real_directory(entry->path()) ? scan.entries : scan.strays).push_back(entry->path());
  }
  return scan;
}

std::vector<CacheEntryInfo> Cache::list() const {
  std::vector<CacheEntryInfo> out;
  for (const fs::path& entry : scan_objects(root_ / "objects").entries) {
    CacheEntryInfo info;
    info.key = entry.filename().string();
    try {
      const auto m = io::read_json(entry / "manifest.json");
      info.stage_type = m.value("stage", "?");
      info.created = m.value("created", "?");
    } catch (const std::exception&) {
      info.stage_type = "(corrupt)";
    }
    info.bytes = tree_bytes(entry);
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.created < b.created; });
  return out;
}

size_t Cache::gc() {
  require_pipe_cache("collect");
  std::set<std::string> live;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root_ / "index", ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) try {
        live.insert(io::read_json(it->path()).at("key").get<std::string>());
      } catch (const std::exception&) {
      }
  size_t removed = 0;
  const ObjectScan scan = scan_objects(root_ / "objects");
  for (const fs::path& entry : scan.entries)
    if (!live.count(entry.filename().string()) && fs::remove_all(entry, ec) != static_cast<uintmax_t>(-1)) ++removed;
  for (const fs::path& stray : scan.strays) fs::remove(stray, ec);
  fs::remove_all(scratch(), ec);
  // What stages cache for themselves is not tracked per run; it is rebuilt on demand.
  fs::remove_all(stage_caches(), ec);
  return removed;
}

// Only what the cache writes goes: a --cache-dir that names a directory holding other files
// (a typo such as `--cache-dir .`) loses nothing else.
size_t Cache::clear() {
  require_pipe_cache("clear");
  const size_t n = list().size();
  std::error_code ec;
  for (const char* part : {"objects", "index", "tmp", "stages", kTagName}) fs::remove_all(root_ / part, ec);
  fs::remove(root_, ec);  // only if now empty
  return n;
}

std::vector<std::pair<std::string, std::string>> Cache::verify() const {
  require_pipe_cache("verify");
  std::vector<std::pair<std::string, std::string>> bad;
  const ObjectScan scan = scan_objects(root_ / "objects");
  for (const fs::path& entry : scan.entries) {
    std::string why;
    try {
      why = mismatch(entry, io::read_json(entry / "manifest.json"));
    } catch (const std::exception& e) {
      why = fmt::format("unreadable manifest: {}", e.what());
    }
    if (!why.empty()) bad.emplace_back(entry.string(), why);
  }
  for (const fs::path& stray : scan.strays) bad.emplace_back(stray.string(), "not a cache entry");
  std::sort(bad.begin(), bad.end());
  return bad;
}

namespace {
void diff(const nlohmann::json& a, const nlohmann::json& b, const std::string& path, std::vector<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const auto& k : keys) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!a.contains(k)) out.push_back(p + " added");
      else if (!b.contains(k)) out.push_back(p + " removed");
      else diff(a[k], b[k], p, out);
    }
  } else if (a != b) {
    auto brief = [](const nlohmann::json& j) {
      std::string s = j.dump();
      return s.size() > 40 ? s.substr(0, 12) + "…" : s;
    };
    out.push_back(fmt::format("{} {} -> {}", path, brief(a), brief(b)));
  }
}
}  // namespace

std::string explain_difference(const nlohmann::json& before, const nlohmann::json& now) {
  std::vector<std::string> changes;
  diff(before, now, "", changes);
  if (changes.empty()) return "nothing changed";
  return fmt::format("changed: {}", fmt::join(changes, "; "));
}

}  // namespace v0
}  // namespace pipeline
