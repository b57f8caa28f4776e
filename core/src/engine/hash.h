// Content hashes (XXH3, 128 bits) for cache keys and for checking cache entries.
#pragma once

#include <xxhash.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace pipeline {
inline namespace v0 {

class Hasher {
 public:
  Hasher();
  ~Hasher();
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  Hasher& add(std::string_view bytes);
  // Adds a file's bytes, or a directory's relative names and file bytes in sorted order.
  Hasher& add_path(const std::filesystem::path& path);
  std::string hex() const;  // 32 hex digits

 private:
  XXH3_state_t* state_;
};

std::string hash_hex(std::string_view bytes);
std::string hash_path(const std::filesystem::path& path);

}  // namespace v0
}  // namespace pipeline
