// Every path the engine writes is built from a root it owns (the run directory, the cache) and
// names from the graph file. Names are identifiers (identifier.h); this checks the result all the
// same, so that no name can make the engine write elsewhere.
//
// The check is lexical plus one lstat per component of the name, never a resolution of the
// whole path: the engine calls it for every stage, and canonicalising (realpath of every
// component of the root, again and again) was most of the engine's per-stage time.
#pragma once

#include <filesystem>

namespace pipeline {
inline namespace v0 {

// `root / name`, after checking that `name` is a non-empty relative path without '.' or '..'
// components and that none of its components that already exist below `root` is a symbolic link
// (which could lead anywhere). The root itself may be a link. Throws pipeline::Error naming both
// otherwise.
std::filesystem::path confined_path(const std::filesystem::path& root, const std::filesystem::path& name);

// The lexical checks alone, without a system call: for a root this run created empty (the run
// directory), below which no link exists that the run did not make itself.
std::filesystem::path lexically_confined_path(const std::filesystem::path& root, const std::filesystem::path& name);

}  // namespace v0
}  // namespace pipeline
