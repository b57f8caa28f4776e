// Running one stage under its limits (limits.h) in a process of its own. Stages run in threads
// of one process, and a thread cannot be stopped safely from outside, nor its memory counted
// apart from the others'; a forked child can be killed at its deadline and given an address-space
// limit (RLIMIT_AS) of its own. The child inherits the stage and its inputs as they are in memory,
// logs through a pipe to the parent (which writes the lines to the run's log as its own stage
// would), and hands its outputs back through their codecs, written into `scratch`; so a stage with
// limits must have a codec for every output (build_graph checks). Its progress is not shown.
#pragma once

#include "execute.h"
#include "host_registry.h"
#include "stage_limits.h"

#include <filesystem>
#include <string>

namespace pipeline {
inline namespace v0 {

// Runs the invocation in a child process under `limits` and returns what execute_stage would.
// Throws pipeline::Error naming the stage, the limit and what the stage used when it exceeds a
// limit, the stage's own message when it fails, Cancelled when `invocation.cancel` is set while
// it runs (the child is killed). `scratch` is created and removed.

StageOutcome execute_isolated(const StageInvocation& invocation, const StageLimits& limits, const HostRegistry& registry,
                              const std::filesystem::path& scratch);

}  // namespace v0
}  // namespace pipeline
