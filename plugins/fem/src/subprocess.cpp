#include "subprocess.h"

#include "posix_process.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::fem {

ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& working_dir,
                          std::chrono::seconds timeout) {
  if (argv.empty()) throw Error("run_process: empty argument vector");
  fem_posix::Outcome outcome = fem_posix::run_on_pty(
      argv, working_dir.string(), static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()));
  if (!outcome.failure.empty()) throw Error(fmt::format("cannot run '{}': {}", argv[0], outcome.failure));
  return {outcome.exit_code, outcome.signal, outcome.timed_out, std::move(outcome.output)};
}

}  // namespace pipeline::fem
