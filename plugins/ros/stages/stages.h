// The ros plugin's stages: readers and a writer of ROS 1 bags, and the Baxter backend.
#pragma once

#include <pipe/sdk.h>
#include <pipe/vocab/executor.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>
#include <pipe/vocab/robot.h>

namespace pipeline::rosbridge {

// Shared by the readers: a bag file or directory of bags, from the parameter or the input.
struct BagReaderStage : Stage {
  using Stage::Stage;
  Input<Path> bags = optional_input<Path>("bags", "A bag or directory of bags (ros.write_bag); overrides `path`.");
  Param<std::filesystem::path> path = param("path", std::filesystem::path(), "A .bag file or a directory of them.").existing();
  Param<double> time_origin =
      param("time_origin", 0.0, "Seconds subtracted from every stamp (use the same value for all readers of one recording).")
          .unit("s");
  std::vector<std::filesystem::path> files(const Context& ctx) const;
};

struct ReadGlove : BagReaderStage {
  ReadGlove();
  Output<GloveStreams> streams = output<GloveStreams>("streams", "One recording per bag (id = file name), in name order.");
  Output<Table> resampling = output<Table>(
      "resampling", "Per recording: frames, ticks dropped in gaps, the input rates and the skew of the frames (s).");
  Param<std::string> force_topic =
      param("force_topic", "/force_msg", "fsr_glove/glove (the glove driver's): the 26 sensors through the firmware law.");
  Param<std::string> imu_topic = param("imu_topic", "/tac_glove_imutracker_raw",
                                       "geometry_msgs/PoseArray (the driver's IMU tracker): the 15 IMU orientations.");
  Param<std::vector<std::string>> imu_topics =
      param("imu_topics", std::vector<std::string>{},
            "sensor_msgs/Imu, one topic per IMU in hand.yaml's order (15), for other IMU drivers; replaces imu_topic.");
  Param<std::string> status_topic =
      param("status_topic", "/execution_status", "std_msgs/String: ground-truth segmentation (optional topic).");
  Param<std::string> info_topic = param("info_topic", "/pipe/recording_info", "std_msgs/String: recording header as JSON (optional topic).");
  Param<std::string> clock = param("clock", "receive",
                                   "Message times: the bag's receive times (one clock for all topics; the driver's IMU "
                                   "tracker leaves its header unset) or the header stamps.")
                                 .choices({"receive", "header"});
  // The driver's IMU loop runs every 20 ms: the slower of its two streams.
  Param<double> rate = param("rate", 50.0, "Rate of the common clock the streams are resampled onto.").range(0.1, 10000).unit("Hz");
  Param<std::string> method =
      param("method", "linear", "Resampling: linear (slerp for orientations) or the nearest sample.").choices({"linear", "nearest"});
  Param<double> max_gap =
      param("max_gap", 0.1, "Ticks inside a longer gap between two messages of a topic are dropped.").range(0, 60).unit("s");
  void run(Context& ctx) const override;
};

struct ReadVicon : BagReaderStage {
  ReadVicon();
  Output<MocapRecordings> recordings = output<MocapRecordings>("recordings", "One recording per bag (id = file name).");
  Param<std::string> prefix = param("prefix", "/vicon", "Topic prefix of vicon_bridge: <prefix>/<subject>/<segment>.");
  Param<std::string> tf_topic =
      param("tf_topic", "/tf", "tf2_msgs/TFMessage where vicon_bridge broadcasts the bodies (child frames <prefix>/...).");
  Param<std::string> source = param("source", "auto",
                                    "Poses from the per-body topics, from tf, or auto: the topics when the bag has any "
                                    "under the prefix, else tf.")
                                  .choices({"auto", "topics", "tf"});
  Param<std::vector<std::string>> bodies = param(
      "bodies", std::vector<std::string>{}, "Bodies to read ('Subject:Segment' or a name for /vicon/name/name); empty: all.");
  Param<double> max_gap = param("max_gap", 0.1, "Longest occlusion filled by lerp and slerp (0: none).").range(0, 10).unit("s");
  void run(Context& ctx) const override;
};

struct ReadRobot : BagReaderStage {
  ReadRobot();
  Output<Table> samples = output<Table>(
      "samples", "One row per robot action instance (nn.read_robot's layout): trial, action, next_action, Fx..Tz, gripper.");
  Output<Table> log = output<Table>("log", "Every row as the original recorder wrote it: trial, time, Fx..Tz, gripper, action.");
  Param<std::string> wrench_topic = param("wrench_topic", "/robot/limb/left/endpoint_state",
                                          "baxter_core_msgs/EndpointState or geometry_msgs/WrenchStamped.");
  Param<std::string> joint_states_topic = param("joint_states_topic", "/robot/joint_states", "sensor_msgs/JointState.");
  Param<std::string> status_topic = param("status_topic", "/execution_status", "std_msgs/String: the action, when it starts.");
  Param<std::string> gripper_joint =
      param("gripper_joint", "left_gripper", "The joint whose position is the gripper reading (0..255 units).");
  void run(Context& ctx) const override;
};

struct ReadJoints : BagReaderStage {
  ReadJoints();
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "The arm's joint names and the gripper's reading range.");
  Output<JointTrajectory> trajectory = output<JointTrajectory>("trajectory", "The measured arm joints of the one bag.");
  Param<std::string> side = param("side", "left", "The arm: joints <side>_s0 .. <side>_w2.").choices({"left", "right"});
  Param<std::string> joint_states_topic = param("joint_states_topic", "/robot/joint_states", "sensor_msgs/JointState.");
  Param<std::string> status_topic = param("status_topic", "/execution_status", "std_msgs/String: labels (optional topic).");
  Param<std::string> gripper_joint = param("gripper_joint", "left_gripper", "The gripper's joint (0..255 units).");
  void run(Context& ctx) const override;
};

struct WriteBag : Stage {
  WriteBag();
  Input<GloveStreams> streams = optional_input<GloveStreams>(
      "streams", "Glove recordings through the firmware law (glove.calibrate's firmware_streams): into <id>.bag.");
  Input<MocapRecordings> mocap = optional_input<MocapRecordings>("mocap", "Vicon recordings: into <id>.bag, beside the glove.");
  Input<Table> log = optional_input<Table>("log", "A robot log (baxter.execute's `log`, or ros.read_robot's): into <trial>.bag.");
  Input<JointTrajectory> trajectory = optional_input<JointTrajectory>("trajectory", "Arm joints: into <robot_bag>.bag.");
  Input<RobotPrimitives> robot = optional_input<RobotPrimitives>("robot", "Gripper range for `trajectory` (default: the Robotiq's).");
  Output<Path> directory = output<Path>("directory", "The directory of bags.");
  Param<std::filesystem::path> output_dir =
      param("output_dir", std::filesystem::path(), "Where the bags go; empty: this stage's artifacts/bags.");
  Param<std::string> robot_bag = param("robot_bag", "robot", "Bag name for a log without a trial column and for `trajectory`.");
  Param<double> time_origin = param("time_origin", 0.0, "Seconds added to every time to make the stamp.").unit("s");
  Param<std::string> side = param("side", "left", "The arm.").choices({"left", "right"});
  Param<std::string> gripper_joint = param("gripper_joint", "left_gripper", "The gripper's joint in the joint states.");
  void run(Context& ctx) const override;
};

struct BaxterBackend : Stage {
  BaxterBackend();
  Output<ExecutionBackend> backend = output<ExecutionBackend>("backend", "Connect to baxter.execute's `backend`.");
  Param<std::string> master_uri = param("master_uri", "", "ROS master (http://host:11311); empty: ROS_MASTER_URI.");
  Param<std::string> side = param("side", "left", "The arm that acts on the cap.").choices({"left", "right"});
  Param<std::string> joint_command_topic = param("joint_command_topic", "", "Empty: /robot/limb/<side>/joint_command.");
  Param<std::string> joint_states_topic = param("joint_states_topic", "/robot/joint_states", "sensor_msgs/JointState.");
  Param<std::string> wrench_topic = param("wrench_topic", "", "Empty: /robot/limb/<side>/endpoint_state.");
  Param<std::string> wrench_type = param("wrench_type", "EndpointState", "Message type of the wrench topic.")
                                       .choices({"EndpointState", "WrenchStamped"});
  Param<std::string> gripper_topic = param("gripper_topic", "", "Empty: /robot/end_effector/<side>_gripper/command.");
  Param<int64_t> gripper_id = param("gripper_id", int64_t{65538}, "EndEffectorCommand id of the gripper.").range(0, 4294967295.0);
  Param<std::string> gripper_joint = param("gripper_joint", "", "Joint with the gripper reading (0..255); empty: <side>_gripper.");
  Param<std::string> task_complete_topic = param(
      "task_complete_topic", "/pipe/task_complete", "std_msgs/Bool: the operator's verdict that the lid is off; empty: never.");
  Param<double> connect_timeout =
      param("connect_timeout", 3.0, "Wait for the master, the robot's subscriptions and first states.").range(0.1, 60).unit("s");
  Param<double> state_timeout =
      param("state_timeout", 0.5, "Stop the arm when joint states stop for this long while moving.").range(0.01, 10).unit("s");
  Param<double> max_start_error = param("max_start_error", 0.05, "Largest gap between a trajectory's start and the arm.")
                                      .range(0, 3.2).unit("rad");
  void run(Context& ctx) const override;
};

void register_stages(Registry& r);

}  // namespace pipeline::rosbridge
