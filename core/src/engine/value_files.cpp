#include "value_files.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;

std::string payload_name(const std::string& port, const Codec& codec) {
  return codec.extension.empty() ? port : port + "." + codec.extension;
}

static fs::path sidecar(const fs::path& payload) { return payload.string() + ".meta.json"; }

static std::string sidecar_text(const ValueType& type) {
  const nlohmann::json meta = {{"type", type.info.name}, {"format_version", type.info.codec->version}, {"writer", "pipe " PIPE_VERSION}};
  return meta.dump(2) + "\n";
}

static const Codec& codec_of(const ValueType& type) {
  if (!type.info.codec) throw Error(fmt::format("value type '{}' has no codec and cannot be written to a file", type.info.name));
  return *type.info.codec;
}

void write_unpublished_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw Error(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
}

void write_value_unpublished(const Value& value, const ValueType& type, const fs::path& payload) {
  const Codec& codec = codec_of(type);
  if (codec.extension.empty()) fs::create_directory(payload);  // a directory codec fills a fresh directory
  codec.write(value, payload);
  write_unpublished_file(sidecar(payload), sidecar_text(type));
}

void write_value(const Value& value, const ValueType& type, const fs::path& payload, const fs::path& scratch) {
  const Codec& codec = codec_of(type);
  const fs::path parent = payload.has_parent_path() ? payload.parent_path() : fs::path(".");
  const fs::path aside = scratch.empty() ? parent : scratch;
  fs::create_directories(parent);
  fs::create_directories(aside);
  static std::atomic<uint64_t> counter{0};
  // The temporary name ends in the payload's own, so a codec that looks at the extension sees it.
  const fs::path tmp =
      aside / fmt::format(".partial.{}.{}.{}", static_cast<long>(::getpid()), counter.fetch_add(1), payload.filename().string());
  try {
    if (codec.extension.empty()) fs::create_directories(tmp);  // a directory codec fills a fresh directory
    codec.write(value, tmp);
    std::error_code ec;
    fs::remove_all(payload, ec);
    fs::rename(tmp, payload);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  io::write_file_atomic(sidecar(payload), sidecar_text(type));
}

ValuePtr read_value(const fs::path& payload, const std::string& expected, const HostRegistry& registry) {
  if (!fs::exists(payload)) throw Error(fmt::format("{}: no such file", payload.string()));
  std::string type_name = expected;
  int version = 0;
  if (fs::exists(sidecar(payload))) {
    const auto meta = io::read_json(sidecar(payload));
    if (!meta.contains("type") || !meta.contains("format_version"))
      throw Error(fmt::format("{}: sidecar lacks 'type' or 'format_version'", sidecar(payload).string()));
    if (!meta["type"].is_string() || !meta["format_version"].is_number_integer())
      throw Error(fmt::format("{}: 'type' must be a string and 'format_version' an integer", sidecar(payload).string()));
    type_name = meta["type"].get<std::string>();
    version = meta["format_version"].get<int>();
    if (expected != Value::kTypeName && type_name != expected)
      throw Error(fmt::format("{} holds a {}, expected a {}", payload.string(), type_name, expected));
  } else if (expected == Value::kTypeName) {
    throw Error(fmt::format("{}: no {} sidecar says which type it holds", payload.string(), sidecar(payload).filename().string()));
  }
  const ValueType* type = registry.value_type(type_name);
  if (!type) throw Error(fmt::format("{} holds type '{}', which no loaded plugin registers", payload.string(), type_name));
  if (!type->info.codec) throw Error(fmt::format("value type '{}' has no codec and cannot be read from a file", type_name));
  const Codec& codec = *type->info.codec;
  if (version == 0) version = codec.version;
  if (version < codec.min_version || version > codec.version)
    throw Error(fmt::format("{} was written in {} format version {}; this pipe reads versions {} to {}", payload.string(), type_name,
                            version, codec.min_version, codec.version));
  ValuePtr value;
  try {
    value = codec.read(payload, version);
  } catch (const nlohmann::json::exception& e) {
    // Codecs read their JSON with nlohmann's checked accessors (at, get); a missing key or a
    // value of the wrong type in a file is the file's fault, and the message names the file.
    throw Error(fmt::format("{}: not a readable {}: {}", payload.string(), type_name, e.what()));
  }
  if (!value) throw Error(fmt::format("{}: the {} codec returned nothing", payload.string(), type_name));
  return value;
}

}  // namespace v0
}  // namespace pipeline
