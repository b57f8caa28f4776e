// Running one stage: the Context implementation shared by `pipe run`, `pipe exec` and the
// test harness, so a stage behaves the same in all three.
#pragma once

#include "progress.h"

#include <pipe/stage.h>
#include <pipe/value.h>

#include <nlohmann/json.hpp>
#include <spdlog/sinks/sink.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct StageInvocation {
  const Stage* stage = nullptr;
  std::string id;
  const nlohmann::json* params = nullptr;   // resolved, every parameter present
  std::vector<std::vector<ValuePtr>> inputs;  // per input port of the spec
  uint64_t seed = 0;
  unsigned threads = 1;
  std::vector<spdlog::sink_ptr> sinks;        // where the stage's log goes
  spdlog::level::level_enum level = spdlog::level::info;
  std::filesystem::path artifacts;            // created on first use by the stage
  const std::atomic<bool>* cancel = nullptr;
  ProgressBoard* progress = nullptr;          // may be null
};

struct StageOutcome {
  std::vector<ValuePtr> outputs;      // per output port of the spec, all set
  std::vector<std::string> warnings;  // warnings the stage logged
  bool artifacts_used = false;
};

// Runs the stage; exceptions from it propagate. Throws pipeline::Error if an output is left unset.
StageOutcome execute_stage(const StageInvocation& invocation);

}  // namespace v0
}  // namespace pipeline
