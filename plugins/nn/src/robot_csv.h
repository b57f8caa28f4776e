// Baxter execution logs (data README, robot/): header-less CSV rows
// `sec, nsec, Fx, Fy, Fz, Tx, Ty, Tz, gripper, action`, one file per successful trial.
#pragma once

#include "samples.h"

#include <filesystem>
#include <vector>

namespace pipeline::nn {

// Cuts one trial into action instances at label changes and returns one sample per instance:
// its post-condition is the first row of the following instance (the state when the next
// action began) or, for the last instance, the file's last row; the last instance's next action
// is "end". Errors name the file and line.
RobotSamples read_robot_trial(const std::filesystem::path& csv);

// Every file matching `*<pattern>*.csv` in `directory`, in name order.
RobotSamples read_robot_trials(const std::filesystem::path& directory, const std::string& pattern);

}  // namespace pipeline::nn
