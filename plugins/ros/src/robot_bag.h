// Baxter execution recordings as ROS 1 bags: the wrist wrench (baxter_core_msgs/EndpointState,
// what Baxter publishes on /robot/limb/<side>/endpoint_state, or geometry_msgs/WrenchStamped),
// sensor_msgs/JointState on /robot/joint_states (the arm joints <side>_s0..w2 and the gripper
// as the joint `gripper_joint`, its position in the recordings' 0..255 units), and the action
// label as std_msgs/String on /execution_status, published when an action starts.
//
// A log row is made as the original recorder (force_torque_writer) made them: one per wrench
// message, once a wrench, a gripper reading and a label have all been heard, with the latest
// gripper reading and label.
#pragma once

#include "bag_io.h"

#include <pipe/types.h>
#include <pipe/vocab/robot.h>

#include <Eigen/Core>

#include <utility>

namespace pipeline::rosbridge {

using Wrench = Eigen::Matrix<double, 6, 1>;  // Fx Fy Fz (N) Tx Ty Tz (N m)

struct RobotTopics {
  std::string side = "left";
  std::string wrench = "/robot/limb/left/endpoint_state";
  std::string joint_states = "/robot/joint_states";
  std::string status = "/execution_status";
  std::string gripper_joint = "left_gripper";
};

enum class WrenchType { EndpointState, WrenchStamped };
WrenchType wrench_type_from_name(const std::string& name);  // throws pipeline::Error
const char* wrench_type_name(WrenchType type);

struct RobotLogRow {
  double time = 0;  // s, the wrench message's stamp minus the time origin
  Wrench wrench = Wrench::Zero();
  double gripper = 0;
  std::string action;
};
using RobotLog = std::vector<RobotLogRow>;

// Throws pipeline::Error naming the file and the missing topics, or a topic of the wrong type.
RobotLog read_robot_log(const std::filesystem::path& file, const RobotTopics& topics, double time_origin);
// The wrench is written as geometry_msgs/WrenchStamped (a log has no end-point pose).
void write_robot_log(rosbag::Bag& bag, const RobotLog& log, const RobotTopics& topics, double time_origin);

// The layout of baxter.execute's `log` (time, Fx..Tz, gripper, action), with a leading `trial`
// column; and back (a table without `trial` is one trial named `default_trial`).
Table robot_log_table(const std::vector<std::pair<std::string, RobotLog>>& trials);
std::vector<std::pair<std::string, RobotLog>> robot_logs_from_table(const Table& table, const std::string& default_trial);

// The action instances of nn.read_robot: each maximal run of one label is an instance whose
// post-condition is the first row of the next run (the file's last row for the last run); its
// next action is that run's label ("end" after the last). Columns: trial, action, next_action,
// Fx, Fy, Fz, Tx, Ty, Tz, gripper. Labels must be action names (kHumanActions).
Table action_instances(const std::vector<std::pair<std::string, RobotLog>>& trials);

// The arm's joint states as a trajectory: the messages that carry all seven joints
// <side>_<name> in `arm_joints`; the gripper opening from the gripper joint's latest reading
// through `gripper` (the reading's open/closed ends, the stroke). Labels: the latest status.
JointTrajectory read_joint_states(const std::filesystem::path& file, const RobotTopics& topics,
                                  const std::vector<std::string>& arm_joints, const GripperDescription& gripper,
                                  double time_origin);
void write_joint_states(rosbag::Bag& bag, const JointTrajectory& trajectory, const RobotTopics& topics,
                        const GripperDescription& gripper, double time_origin);

// Gripper opening (m) <-> reading (the recordings' units), linear between the two ends.
double gripper_reading(const GripperDescription& g, double opening);
double gripper_opening(const GripperDescription& g, double reading);

}  // namespace pipeline::rosbridge
