// Where tests find things: the real data in ../shared, the repository, the built `pipe`.
#pragma once

#include <filesystem>
#include <string>

namespace pipe_test {

// The shared data folder (PIPE_SHARED_DIR, default ../shared beside the checkout); a missing
// folder fails the test rather than skipping it.
std::filesystem::path shared_dir();
// shared_dir()/data/openbottle
std::filesystem::path openbottle_dir();
std::filesystem::path source_dir();
std::filesystem::path pipe_binary();

// A fresh empty directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command line and captures its output.
CommandResult run_command(const std::string& command_line);
// Runs the built `pipe` with these arguments (each shell-quoted), in `cwd` if given, with PIPE_DATA
// the shared folder's data/ unless the environment sets it.
CommandResult run_pipe(const std::string& arguments, const std::filesystem::path& cwd = {});

}  // namespace pipe_test
