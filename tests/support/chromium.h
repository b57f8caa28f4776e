// Headless Chromium for tests that open a written page from disk: a fresh profile and HOME under
// a scratch directory (it never sees the real home), no name resolution (a page must need no
// network), killed after 60 s, WebGL in software. Tests skip when Chromium is absent (scripts/setup.sh installs it).
#pragma once

#include "test_env.h"

#include <filesystem>
#include <string>
#include <vector>

namespace pipe_test {

bool chromium_installed();

// Runs Chromium with `arguments` after the headless, sandbox and profile flags, from an argument
// vector (`env` sets the variables), so no path is ever read by a shell.
CommandResult chromium(const std::filesystem::path& scratch, const std::vector<std::string>& arguments);

// The lines of Chromium's output that are console messages of a page.
std::vector<std::string> console_lines(const std::string& output);

// The width and height a PNG's header gives ({0, 0} when `bytes` is no PNG).
std::pair<uint32_t, uint32_t> png_size(const std::string& bytes);

}  // namespace pipe_test
