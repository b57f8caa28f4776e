// Reader of the human demonstration windows (`human/<action>_windows.mat`, MATLAB 5): rows come
// in pairs, the pre-condition row of an action instance and its post-condition row. Columns:
// 0 seconds, 1 nanoseconds, 2 frame index, 3..135 hand pose, 136..161 Velostat force, and 162,
// on pre-condition rows, the 13-entry index of the action that followed.
#pragma once

#include <pipe/vocab/windows.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::glove {

struct WindowFileOptions {
  // The action the file holds; empty takes it from the file name `<action>_windows.mat`.
  std::string action;
};

// Reads one file. Throws pipeline::Error naming the file and the variable, row or column at fault
// (missing variable, wrong class or column count, odd row count, non-finite value, next action
// outside the vocabulary) and returns nothing partial.
HumanWindows read_window_file(const std::filesystem::path& file, const WindowFileOptions& options = {});

// Reads the files in order and concatenates their pairs.
HumanWindows read_window_files(const std::vector<std::filesystem::path>& files);

// The `*_windows.mat` files of a directory, sorted by name; throws when there are none.
std::vector<std::filesystem::path> list_window_files(const std::filesystem::path& directory);

}  // namespace pipeline::glove
