// The data root: the one folder where the recordings a graph file reads are found. A path
// parameter written `$data/openbottle/robot` names `openbottle/robot` under it, so a graph file
// need not know where a lab keeps its recordings. It is, in this order, `pipe --data DIR`, the
// environment's PIPE_DATA, or ../shared/data; a relative one is taken from the current directory.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace pipeline {
inline namespace v0 {

// What `pipe --data DIR` sets, before any graph file is read; an empty path goes back to
// PIPE_DATA or the default.
void set_data_root(const std::filesystem::path& dir);

// The data root, absolute, and where it came from ("--data", "PIPE_DATA" or "the default").
std::filesystem::path data_root();
std::string data_root_origin();

// `$data` or `$data/REST` as the path under the data root; anything else: nullopt.
std::optional<std::filesystem::path> data_path(const std::string& value);

// For a path that does not exist: how to point the data root at the recordings when the path
// lies under it; "" when it does not.
std::string data_root_hint(const std::filesystem::path& missing);

}  // namespace v0
}  // namespace pipeline
