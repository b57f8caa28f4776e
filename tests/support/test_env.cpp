#include "test_env.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <sys/wait.h>

namespace pipe_test {
namespace {

std::filesystem::path from_env(const char* name, const char* configured) {
  const char* value = std::getenv(name);
  return std::filesystem::path(value && *value ? value : configured).lexically_normal();
}

}  // namespace

std::filesystem::path shared_dir() {
  const auto dir = from_env("PIPE_SHARED_DIR", PIPE_DEFAULT_SHARED_DIR);
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error("the shared data folder " + dir.string() + " does not exist; set PIPE_SHARED_DIR");
  return dir;
}
std::filesystem::path openbottle_dir() { return shared_dir() / "data" / "openbottle"; }
std::filesystem::path source_dir() { return from_env("PIPE_SOURCE_DIR", PIPE_DEFAULT_SOURCE_DIR); }
std::filesystem::path pipe_binary() { return from_env("PIPE_BINARY", PIPE_DEFAULT_BINARY); }

TempDir::TempDir() {
  std::random_device device;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = std::filesystem::temp_directory_path() / ("pipe-test-" + std::to_string(device()));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  FILE* pipe = ::popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command_line);
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

CommandResult run_pipe(const std::string& arguments, const std::filesystem::path& cwd) {
  std::string line;
  if (!cwd.empty()) line = "cd '" + cwd.string() + "' && ";
  // The graph files' $data/... paths name the recordings in the shared folder wherever a test runs.
  if (!std::getenv("PIPE_DATA"))
    line += "PIPE_DATA='" + (from_env("PIPE_SHARED_DIR", PIPE_DEFAULT_SHARED_DIR) / "data").string() + "' ";
  line += "'" + pipe_binary().string() + "' " + arguments;
  return run_command(line);
}

}  // namespace pipe_test
