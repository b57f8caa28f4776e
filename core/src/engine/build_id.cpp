#include "build_id.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace pipeline {
inline namespace v0 {

namespace {

template <typename T>
bool read_at(std::ifstream& in, uint64_t offset, T* out, size_t count = 1) {
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(sizeof(T) * count));
  return static_cast<bool>(in);
}

// The NT_GNU_BUILD_ID note among the notes of one PT_NOTE segment (4-byte aligned fields).
std::string build_id_in_notes(const std::vector<unsigned char>& notes) {
  constexpr size_t kHeader = 3 * sizeof(uint32_t);
  const auto aligned = [](size_t n) { return (n + 3) & ~size_t{3}; };
  for (size_t at = 0; at + kHeader <= notes.size();) {
    uint32_t name_size, desc_size, type;
    std::memcpy(&name_size, &notes[at], 4);
    std::memcpy(&desc_size, &notes[at + 4], 4);
    std::memcpy(&type, &notes[at + 8], 4);
    const size_t name_at = at + kHeader, desc_at = name_at + aligned(name_size);
    if (desc_at < name_at || desc_at + desc_size > notes.size() || desc_at + desc_size < desc_at) return "";
    if (type == NT_GNU_BUILD_ID && name_size == 4 && std::memcmp(&notes[name_at], "GNU", 4) == 0 && desc_size > 0) {
      static const char digits[] = "0123456789abcdef";
      std::string hex;
      for (size_t i = 0; i < desc_size; ++i) {
        hex += digits[notes[desc_at + i] >> 4];
        hex += digits[notes[desc_at + i] & 15];
      }
      return hex;
    }
    at = desc_at + aligned(desc_size);
  }
  return "";
}

}  // namespace

std::string elf_build_id(const std::filesystem::path& file) {
  // Plugins are built for this host: 64-bit ELF of the host's byte order only.
  std::ifstream in(file, std::ios::binary);
  Elf64_Ehdr header;
  if (!in || !read_at(in, 0, &header) || std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0 ||
      header.e_ident[EI_CLASS] != ELFCLASS64 || header.e_phentsize != sizeof(Elf64_Phdr) || header.e_phnum == 0)
    return "";
  std::vector<Elf64_Phdr> segments(header.e_phnum);
  if (!read_at(in, header.e_phoff, segments.data(), segments.size())) return "";
  constexpr uint64_t kLargestNotes = 1 << 16;  // a bad header must not size an allocation
  for (const Elf64_Phdr& segment : segments) {
    if (segment.p_type != PT_NOTE || segment.p_filesz == 0 || segment.p_filesz > kLargestNotes) continue;
    std::vector<unsigned char> notes(segment.p_filesz);
    if (!read_at(in, segment.p_offset, notes.data(), notes.size())) return "";
    if (std::string id = build_id_in_notes(notes); !id.empty()) return id;
  }
  return "";
}

}  // namespace v0
}  // namespace pipeline
