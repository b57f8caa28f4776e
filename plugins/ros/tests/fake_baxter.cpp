// A stand-in for the robot in the integration test: follows the joint commands (position mode:
// the arm is where it was told; velocity mode with zeros: it stays), closes and opens the gripper
// on EndEffectorCommand, publishes /robot/joint_states and the end-point wrench at 100 Hz, and
// writes every command it receives to a log file, one line each, as soon as it arrives:
//   J <mode> <name>=<value> ...      G <command> <sequence> <id>
// Usage: pipe_ros_fake_baxter LOG q0 q1 q2 q3 q4 q5 q6   (the arm's start, rad; the left arm)
#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndpointState.h>
#include <baxter_core_msgs/JointCommand.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kJoints = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};

volatile std::sig_atomic_t stop_requested = 0;
void on_signal(int) { stop_requested = 1; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 9) {
    std::fprintf(stderr, "usage: %s LOG q0 .. q6\n", argv[0]);
    return 2;
  }
  std::FILE* log = std::fopen(argv[1], "w");
  if (!log) {
    std::perror(argv[1]);
    return 1;
  }
  std::vector<double> q;
  for (int i = 2; i < 9; ++i) q.push_back(std::strtod(argv[i], nullptr));
  ros::init(argc, argv, "fake_baxter", ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  ros::NodeHandle node;
  bool gripped = false;
  int commands = 0;
  auto joints = node.subscribe<baxter_core_msgs::JointCommand>(
      "/robot/limb/left/joint_command", 1000, [&](const baxter_core_msgs::JointCommand::ConstPtr& m) {
        std::fprintf(log, "J %d", m->mode);
        for (size_t i = 0; i < m->names.size() && i < m->command.size(); ++i)
          std::fprintf(log, " %s=%.17g", m->names[i].c_str(), m->command[i]);
        std::fprintf(log, "\n");
        std::fflush(log);
        ++commands;
        if (m->mode != baxter_core_msgs::JointCommand::POSITION_MODE) return;
        for (size_t i = 0; i < m->names.size() && i < m->command.size(); ++i)
          for (size_t j = 0; j < kJoints.size(); ++j)
            if (m->names[i] == kJoints[j]) q[j] = m->command[i];
      });
  auto gripper = node.subscribe<baxter_core_msgs::EndEffectorCommand>(
      "/robot/end_effector/left_gripper/command", 100, [&](const baxter_core_msgs::EndEffectorCommand::ConstPtr& m) {
        std::fprintf(log, "G %s %u %u\n", m->command.c_str(), m->sequence, m->id);
        std::fflush(log);
        if (m->command == baxter_core_msgs::EndEffectorCommand::CMD_GRIP) gripped = true;
        if (m->command == baxter_core_msgs::EndEffectorCommand::CMD_RELEASE) gripped = false;
      });
  auto state_pub = node.advertise<sensor_msgs::JointState>("/robot/joint_states", 10);
  auto wrench_pub = node.advertise<baxter_core_msgs::EndpointState>("/robot/limb/left/endpoint_state", 10);
  ros::WallRate rate(100);
  while (!stop_requested && ros::ok()) {
    ros::spinOnce();
    sensor_msgs::JointState s;
    s.header.stamp = ros::Time::now();
    s.name = kJoints;
    s.position = q;
    s.name.push_back("left_gripper");
    s.position.push_back(gripped ? 255 : 12);
    state_pub.publish(s);
    baxter_core_msgs::EndpointState e;
    e.header.stamp = s.header.stamp;
    e.pose.orientation.w = 1;
    e.wrench.force.z = gripped ? -20.0 : -2.0;
    e.wrench.torque.z = 0.001 * commands;
    wrench_pub.publish(e);
    rate.sleep();
  }
  std::fclose(log);
  ros::shutdown();
  return 0;
}
