// The real Baxter recordings (robot/*.csv: sec, nsec, Fx, Fy, Fz, Tx, Ty, Tz, gripper, action)
// and per-action statistics of any such log.
#pragma once

#include "executor.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pipeline::baxter {

// Reads one recording; errors name the file and line.
std::vector<SensorSample> read_recording(const std::filesystem::path& csv);

// The actions in order (consecutive equal labels merged; "end" and empty labels dropped).
std::vector<std::string> action_sequence(const std::vector<SensorSample>& samples);

struct ChannelStats {
  Eigen::Matrix<double, 7, 1> mean = Eigen::Matrix<double, 7, 1>::Zero();  // Fx..Tz, gripper
  Eigen::Matrix<double, 7, 1> stddev = Eigen::Matrix<double, 7, 1>::Zero();
  size_t samples = 0;
};

// Per action label, over all the logs given.
std::map<std::string, ChannelStats> per_action_stats(const std::vector<std::vector<SensorSample>>& logs);

}  // namespace pipeline::baxter
