// The real Baxter recordings (robot/*.csv, robot_feb17/*.csv: sec, nsec, Fx, Fy, Fz, Tx, Ty, Tz,
// gripper, action) and per-action statistics of any such log.
#pragma once

#include "executor.h"

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pipeline::baxter {

// Reads one recording; errors name the file and line.
std::vector<SensorSample> read_recording(const std::filesystem::path& csv);

// Every file of a recordings directory, in name order. Anything but a .csv file is an error naming
// it: the original's `*success*` pattern silently skipped a misspelt `sucess` file (notes 3.4),
// so no name pattern picks the files here.
std::vector<std::filesystem::path> recording_files(const std::filesystem::path& directory);

// The executions of one recording. Rows labelled `end` (robot_feb17/: the robot's planner said the
// task was finished) are no action: they close an execution and are dropped, and the rows after
// them are another execution on the same bottle (01success.csv holds two).
std::vector<std::vector<SensorSample>> split_executions(const std::vector<SensorSample>& samples);

// The gripper's reading closed on a cap: the most frequent reading above `open_reading` + 50 units
// (the closing motion passes through each lower value for a tenth of a second). It names the
// bottle where a recording does not (robot_feb17/): the cap diameter sets it. Throws when the
// gripper never closed.
double closed_gripper_reading(const std::vector<SensorSample>& samples, double open_reading);

// The actions in order (consecutive equal labels merged; "end" and empty labels dropped).
std::vector<std::string> action_sequence(const std::vector<SensorSample>& samples);

// The duration of every run of consecutive samples labelled `label` (last minus first sample time).
std::vector<double> segment_durations(const std::vector<SensorSample>& samples, const std::string& label);

// Every run of consecutive samples labelled `label`, as the indices of its first and last sample.
std::vector<std::pair<size_t, size_t>> label_runs(const std::vector<SensorSample>& samples, const std::string& label);

// The right hand's hand-over as the approach durations show it (notes section 4: a failed grasp
// is retried after `attempt_time` s of sleeps). The median approach is taken as one grasp (most
// approaches need one); each further `attempt_time` of excess, rounded, is a failed grasp.
struct HandoverEstimate {
  int approaches = 0, failed_grasps = 0;
  double single_grasp_duration = 0;  // s, the median
  double failure_probability() const { return failed_grasps / static_cast<double>(approaches + failed_grasps); }
};
HandoverEstimate estimate_handover(const std::vector<double>& approach_durations, double attempt_time);

struct ChannelStats {
  Eigen::Matrix<double, 7, 1> mean = Eigen::Matrix<double, 7, 1>::Zero();  // Fx..Tz, gripper
  Eigen::Matrix<double, 7, 1> stddev = Eigen::Matrix<double, 7, 1>::Zero();
  size_t samples = 0;
};

// Per action label, over all the logs given.
std::map<std::string, ChannelStats> per_action_stats(const std::vector<std::vector<SensorSample>>& logs);

}  // namespace pipeline::baxter
