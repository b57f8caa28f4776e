#include "fuzz_input.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string_view>
#include <unistd.h>

namespace pipeline::fuzz {

namespace fs = std::filesystem;

fs::path fresh_dir() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "pipe-fuzz-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) std::abort();
    return fs::path(pattern);
  }();
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  return dir;
}

static void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();  // the scratch disk is full: nothing the reader did
}

fs::path write_input(const uint8_t* data, size_t size, const std::string& name) {
  const fs::path path = fresh_dir() / name;
  write_bytes(path, std::string_view(reinterpret_cast<const char*>(data), size));
  return path;
}

// A relative name of plain characters whose every component the file system can hold (a longer
// one made the harness itself throw, not the reader under test).
static bool safe_name(std::string_view name) {
  if (name.empty() || name.front() == '/' || name.find("..") != std::string_view::npos) return false;
  for (size_t begin = 0, end = 0; begin <= name.size(); begin = end + 1) {
    end = std::min(name.find('/', begin), name.size());
    if (end - begin > 255) return false;  // NAME_MAX of Linux file systems
  }
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                    c == '-' || c == '/';
    if (!ok) return false;
  }
  return name.back() != '/';
}

fs::path write_bundle(const uint8_t* data, size_t size, const std::string& default_name) {
  const fs::path dir = fresh_dir();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kHeader = "=== ";
  // Section starts: offsets of "=== " at the start of the input or of a line.
  size_t start = input.compare(0, kHeader.size(), kHeader) == 0 ? 0 : input.find("\n=== ");
  if (start != 0 && start != std::string_view::npos) ++start;
  const std::string_view preamble = input.substr(0, start == std::string_view::npos ? input.size() : start);
  if (!preamble.empty()) write_bytes(dir / default_name, preamble);
  while (start != std::string_view::npos && start < input.size()) {
    const size_t name_end = input.find('\n', start);
    const std::string_view name =
        input.substr(start + kHeader.size(), (name_end == std::string_view::npos ? input.size() : name_end) - start - kHeader.size());
    size_t next = name_end == std::string_view::npos ? std::string_view::npos : input.find("\n=== ", name_end);
    const size_t body = name_end == std::string_view::npos ? input.size() : name_end + 1;
    const size_t body_end = next == std::string_view::npos ? input.size() : next;
    if (safe_name(name)) {
      const fs::path path = dir / std::string(name);
      std::error_code ec;
      fs::create_directories(path.parent_path(), ec);
      // A name that collides with a directory of another section is skipped, like an unsafe one.
      if (!ec && !fs::is_directory(path, ec) && !ec) write_bytes(path, input.substr(body, body_end > body ? body_end - body : 0));
    }
    start = next == std::string_view::npos ? next : next + 1;
  }
  return dir;
}

}  // namespace pipeline::fuzz
