// The real executions' wrist wrench and gripper reading per action, by bottle and day: the
// envelope a simulated execution is drawn against (the sensor test judges the same statistics).
#pragma once

#include "recordings.h"

#include <pipe/types.h>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pipeline::baxter {

// The seven channels of a sensor sample, in the recordings' order, and their units.
inline constexpr std::array<const char*, 7> kSensorChannels = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"};
inline constexpr std::array<const char*, 7> kSensorUnits = {"N", "N", "N", "N m", "N m", "N m", "units of 0.35 mm"};

// One action of one bottle on one day, pooled over the day's executions that have it.
struct RecordedAction {
  std::string recording, day, action;  // recording: the bottle (bottle64, ...); day: its folder's name
  size_t executions = 0;
  ChannelStats stats;
};

// The robot/ bottle whose median closed reading is nearest `reading`: robot_feb17/ names no bottle.
// Throws when none lies within 4 units (1.4 mm; one cap's closed readings spread 0.5-0.6 units).
std::string recording_by_closed_reading(const std::map<std::string, std::vector<double>>& readings, double reading);

// Every recording of every day folder (a folder's name is its day). A file named `bottleNN_...`
// names its bottle; any other file gets the bottle of its nearest closed reading among the files
// that name theirs, of its day and the days before, so list a day that names its bottles first.
std::vector<RecordedAction> read_recorded_actions(const std::vector<std::filesystem::path>& days, double open_reading);

// As a table (recording, day, action, executions, samples, <channel>_mean, <channel>_sd) and back;
// a missing column is an error naming it.
Table recorded_actions_table(const std::vector<RecordedAction>& actions);
std::vector<RecordedAction> recorded_actions_from(const Table& table);

// Where a channel of an action lies in the recordings: the union over the days of mean +- sd (the
// sensor test's envelope; the days disagree, e.g. Tz after a twist).
struct Envelope {
  double low = 0, high = 0;
};
using ActionEnvelopes = std::map<std::string, std::array<Envelope, 7>>;  // action -> per channel
ActionEnvelopes envelopes_of(const std::vector<RecordedAction>& actions, const std::string& recording);

// Pools per-action statistics of more samples into `into` (means and spreads weighted by samples).
void pool_into(std::map<std::string, ChannelStats>& into, const std::map<std::string, ChannelStats>& more);

}  // namespace pipeline::baxter
