// A plugin's build identity: the GNU build ID the linker writes into an ELF file (a hash of what
// it linked). Installing a plugin rewrites its RPATH and stripping drops sections, so its bytes
// change while its code does not; results are keyed on this identity so that they survive both.
#pragma once

#include <filesystem>
#include <string>

namespace pipeline {
inline namespace v0 {

// The build ID of an ELF file as hex digits, or "" when the file is no ELF, carries no build ID
// or cannot be read (the caller then falls back to the file's content hash).
std::string elf_build_id(const std::filesystem::path& file);

}  // namespace v0
}  // namespace pipeline
