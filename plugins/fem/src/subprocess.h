// Runs an external program from an argument vector (never through a shell) and captures what it
// prints. The program's stdout and stderr are attached to a pseudo-terminal: TetGen reports its
// errors on block-buffered stdout and then aborts, which loses the message when stdout is a pipe;
// on a terminal the C library flushes every line.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::fem {

struct ProcessResult {
  int exit_code = -1;    // the exit status, or -1 when killed by a signal
  int signal = 0;        // the terminating signal, 0 if it exited
  bool timed_out = false;
  std::string output;    // stdout and stderr interleaved, "\r\n" turned into "\n"
};

// Throws pipeline::Error if the program cannot be started. `timeout` kills it (SIGKILL) when exceeded.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& working_dir,
                          std::chrono::seconds timeout);

}  // namespace pipeline::fem
