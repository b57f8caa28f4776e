#include "hash.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <vector>

namespace pipeline {
inline namespace v0 {

Hasher::Hasher() : state_(XXH3_createState()) { XXH3_128bits_reset(state_); }
Hasher::~Hasher() { XXH3_freeState(state_); }

Hasher& Hasher::add(std::string_view bytes) {
  // Length-prefix every piece so ("ab","c") and ("a","bc") differ.
  const uint64_t size = bytes.size();
  XXH3_128bits_update(state_, &size, sizeof size);
  XXH3_128bits_update(state_, bytes.data(), bytes.size());
  return *this;
}

Hasher& Hasher::add_path(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(path))
      if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    add("dir");
    for (const auto& f : files) {
      add(fs::relative(f, path).generic_string());
      add_path(f);
    }
    return *this;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open for hashing", path.string()));
  const auto size = static_cast<uint64_t>(fs::file_size(path));
  XXH3_128bits_update(state_, &size, sizeof size);
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    XXH3_128bits_update(state_, buffer.data(), static_cast<size_t>(in.gcount()));
  }
  return *this;
}

std::string Hasher::hex() const {
  const XXH128_hash_t h = XXH3_128bits_digest(state_);
  return fmt::format("{:016x}{:016x}", h.high64, h.low64);
}

std::string hash_hex(std::string_view bytes) { return Hasher().add(bytes).hex(); }
std::string hash_path(const std::filesystem::path& path) { return Hasher().add_path(path).hex(); }

}  // namespace v0
}  // namespace pipeline
