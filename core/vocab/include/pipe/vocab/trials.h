// Executed trials: what a robot did on a bottle and what happened, as facts; the evaluation
// classifies them into the papers' outcome classes.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct TrialRecord {
  std::string bottle;   // BottleSpec::id()
  std::string method;   // "top_down", "bottom_up", "combined", "online", "mirroring", "baseline", ...
  int index = 0;
  uint64_t seed = 0;
  std::vector<std::string> actions;  // executed, cut where the lid came off
  bool opened = false;
  // Whether the same actions open the bottle under nominal physics (no noise): tells a
  // failure of execution from a failure of the action sequence.
  bool opens_nominally = false;
  std::vector<std::string> events;   // physical events: "slip", "missed cap", "lock engaged", ...
  double duration = 0;               // s
};

struct PIPE_VOCAB_API TrialRecords : Value {
  PIPE_VALUE_TYPE("TrialRecords");
  ~TrialRecords() override;
  std::vector<TrialRecord> trials;
};

}  // namespace v0
}  // namespace pipeline
