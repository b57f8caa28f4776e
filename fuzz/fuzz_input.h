// What the fuzz targets share. Most readers take a path, so an input becomes files in a scratch
// directory of the process; a reader that needs several files (a TetGen mesh, a directory codec)
// gets them from one input in the bundle layout below. A reader may refuse any input, but only
// with pipeline::Error (the message the user sees); anything else escapes the target and is a
// finding, as is every crash, sanitizer report and hang.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace pipeline::fuzz {

// The process's scratch directory, emptied: each input starts from nothing.
std::filesystem::path fresh_dir();

// Writes the input as the one file `name` of a fresh directory and returns its path.
std::filesystem::path write_input(const uint8_t* data, size_t size, const std::string& name);

// A bundle is files in one input: each starts with a line "=== NAME" (NAME relative, of
// [A-Za-z0-9._/-], no "..") and holds the bytes up to the newline before the next such line.
// Bytes before the first header are the file `default_name`. fuzz/bundle.py packs a directory
// into a bundle (how the seeds of multi-file readers were made). Returns the fresh directory.
std::filesystem::path write_bundle(const uint8_t* data, size_t size, const std::string& default_name);

}  // namespace pipeline::fuzz
