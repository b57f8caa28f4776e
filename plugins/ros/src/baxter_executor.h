// A real Baxter as an execution backend, over ROS 1 topics:
//  - the planned joint trajectory is published sample by sample, at the trajectory's own times,
//    as baxter_core_msgs/JointCommand in position mode on /robot/limb/<side>/joint_command;
//  - gripper changes as baxter_core_msgs/EndEffectorCommand (grip / release) on
//    /robot/end_effector/<side>_gripper/command;
//  - the arm's joints (and the gripper reading, a joint of the same message) come back from
//    /robot/joint_states, the wrist wrench from /robot/limb/<side>/endpoint_state
//    (baxter_core_msgs/EndpointState, or geometry_msgs/WrenchStamped); each command step logs
//    the latest wrench and gripper reading, which the bottom-up planner observes;
//  - whether the lid is off is the operator's verdict, the latest std_msgs/Bool on
//    `task_complete` (nothing heard: not yet, so a planner goes on up to its action cap).
// On cancellation, on losing the joint states and on any error while moving, the arm is stopped
// by a zero-velocity command. Every wait has a timeout.
#pragma once

#include "robot_bag.h"

#include <pipe/vocab/executor.h>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <memory>
#include <string>

namespace pipeline::rosbridge {

struct BaxterRosOptions {
  std::string master_uri;  // "" : ROS_MASTER_URI
  std::string side = "left";
  std::string joint_command;    // "" : /robot/limb/<side>/joint_command
  std::string joint_states = "/robot/joint_states";
  std::string wrench;           // "" : /robot/limb/<side>/endpoint_state
  WrenchType wrench_type = WrenchType::EndpointState;
  std::string gripper_command;  // "" : /robot/end_effector/<side>_gripper/command
  uint32_t gripper_id = 65538;  // the end effector's id (Baxter's electric gripper)
  std::string gripper_joint;    // "" : <side>_gripper; its position is the reading (0..255)
  std::string task_complete = "/pipe/task_complete";  // "" : never complete
  double connect_timeout = 3;   // s for the master, the robot's subscriptions and first states
  double state_timeout = 0.5;   // s without joint states while moving before the arm is stopped
  double max_start_error = 0.05;  // rad between a trajectory's first sample and the measured joints
  // Fills the defaults that depend on the side; throws pipeline::Error for a bad side.
  BaxterRosOptions resolved() const;
};

class BaxterRosBackend final : public ExecutionBackend {
 public:
  // Connects to the master; throws pipeline::Error when it does not answer.
  explicit BaxterRosBackend(BaxterRosOptions options);
  std::string describe() const override;
  // Waits (up to connect_timeout) for the robot to subscribe to the commands and to publish its
  // joint states and wrench; throws pipeline::Error naming the topic otherwise.
  std::unique_ptr<Executor> start_trial(const ExecutionRequest& request) const override;
  const BaxterRosOptions& options() const { return o_; }

 private:
  BaxterRosOptions o_;
  std::string master_;
};

// The executor of one trial (public for the tests, which inspect what it sent).
class BaxterRosExecutor final : public Executor {
 public:
  BaxterRosExecutor(const BaxterRosOptions& options, const ExecutionRequest& request);
  ~BaxterRosExecutor() override;
  BaxterRosExecutor(const BaxterRosExecutor&) = delete;
  BaxterRosExecutor& operator=(const BaxterRosExecutor&) = delete;

  ArmJoints joints() const override;
  bool gripper_closed() const override { return command_closed_; }
  Eigen::Isometry3d grasp_pose() const override { return grasp_; }
  void run(const JointTrajectory& trajectory) override;
  Eigen::VectorXd observation() const override;
  const std::vector<SensorSample>& log() const override { return log_; }
  bool task_complete() const override;
  std::vector<std::string> events() const override { return events_; }

  // Joint commands published so far, and the rate of the last run() (intervals / s from its first
  // command to its last).
  size_t commands_sent() const { return commands_; }
  double achieved_rate() const { return last_rate_; }

 private:
  struct State;
  void stop_arm();
  void command_gripper(bool close);
  double gripper_reading_now() const;

  BaxterRosOptions o_;
  ExecutionRequest request_;
  std::vector<std::string> names_;  // <side>_s0 .. <side>_w2
  Eigen::Isometry3d grasp_;
  std::shared_ptr<State> state_;    // written by the subscriber callbacks
  bool command_closed_ = false;
  double time_ = 0;                 // s of trajectory executed so far (the log's clock)
  size_t commands_ = 0;
  double last_rate_ = 0;
  std::vector<SensorSample> log_;
  std::vector<std::string> events_;
  std::unique_ptr<ros::CallbackQueue> queue_;
  std::unique_ptr<ros::NodeHandle> node_;
  ros::Publisher joint_pub_, gripper_pub_;
  std::vector<ros::Subscriber> subs_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

}  // namespace pipeline::rosbridge
