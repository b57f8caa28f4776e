// The POSIX half of run_process. It lives in its own namespace and translation unit because
// <unistd.h> declares a function ::pipe, which cannot coexist with namespace pipe in one file.
#pragma once

#include <string>
#include <vector>

namespace fem_posix {

struct Outcome {
  int exit_code = -1;
  int signal = 0;
  bool timed_out = false;
  std::string output;
  std::string failure;  // non-empty: the program could not be started (why)
};

Outcome run_on_pty(const std::vector<std::string>& argv, const std::string& working_dir, long timeout_ms);

}  // namespace fem_posix
