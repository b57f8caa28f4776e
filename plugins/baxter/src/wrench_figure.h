// What the Baxter's wrist read while it executed (AAAI'19 Fig. 9, IROS'17 Fig. 9c-d): one trial's
// force/torque and gripper reading over time, with the real executions' per-action envelope of
// its bottle behind each action, and how all trials' per-action means compare with it.
#pragma once

#include "recorded_wrench.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pipeline::baxter {

// One chart per channel, `wrench_<channel>.svg` in `dir` (wrench_Fx.svg ... wrench_gripper.svg):
// the log as a black curve ("trial 1"), and behind each of its action segments the envelope of that action,
// coloured by action (no band where `envelopes` lacks the action). `what` names the trial in the
// titles ("trial 1 of mirroring on compatibility/1"), `source` the bands ("bottle64 recorded").
void write_wrench_figures(const std::filesystem::path& dir, const std::string& what, const std::vector<SensorSample>& log,
                          const ActionEnvelopes& envelopes, const std::string& source);

// A markdown table, one row per action the envelope has: per channel the trials' pooled mean and
// spread, marked when the mean lies outside the envelope; and a count of the cells inside.
std::string envelope_table(const std::map<std::string, ChannelStats>& trials, size_t trial_count,
                           const ActionEnvelopes& envelopes, const std::string& source);

}  // namespace pipeline::baxter
