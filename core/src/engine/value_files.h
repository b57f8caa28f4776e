// Values on disk: the codec's payload plus a small sidecar `<payload>.meta.json` carrying the
// type name and format version, so a newer pipe never silently misreads an older file.
#pragma once

#include "host_registry.h"

#include <pipe/value.h>

#include <filesystem>
#include <string>

namespace pipeline {
inline namespace v0 {

// "port.npy", or "port" for directory codecs.
std::string payload_name(const std::string& port, const Codec& codec);

// Writes payload and sidecar; throws pipeline::Error when the type has no codec. Both are
// written under temporary names in `scratch` (empty: beside the payload) and renamed into place,
// so an interrupted write never leaves a file that looks like a finished value.
void write_value(const Value& value, const ValueType& type, const std::filesystem::path& payload,
                 const std::filesystem::path& scratch = {});

// The same files, written in place: for a directory nobody reads until it is renamed into place
// whole (a cache entry being assembled), where names aside would only cost renames.
void write_value_unpublished(const Value& value, const ValueType& type, const std::filesystem::path& payload);

// A file in such a directory, written in place.
void write_unpublished_file(const std::filesystem::path& path, const std::string& bytes);

// Reads a value the port of type `expected` accepts ("Value" accepts any). Without a sidecar the
// payload is taken to be `expected` in its current format (files made by other tools, e.g. NumPy).
ValuePtr read_value(const std::filesystem::path& payload, const std::string& expected, const HostRegistry& registry);

}  // namespace v0
}  // namespace pipeline
