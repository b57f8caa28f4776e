// The ROS Baxter backend against a private master and a stand-in robot node, all on loopback:
// every joint command arrives in order with the planned values at the commanded rate, gripper
// commands go out, joint states and the wrench come back, cancellation stops the arm, and a
// missing master or robot is a clear error within the timeout.
#include "stages.h"

#include "baxter_executor.h"
#include "ros_master.h"

#include <pipe/testing.h>

#include <std_msgs/Bool.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_env.h"

#include <atomic>
#include <cstdio>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace pipeline::rosbridge {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

const ArmJoints kStart = (ArmJoints() << 0.8, -0.6, -0.9, 1.9, 0.6, 1.0, -0.3).finished();

struct Command {
  int mode = 0;
  std::vector<std::string> names;
  std::vector<double> values;
};

struct RobotLogFile {
  std::vector<Command> joints;
  std::vector<std::string> gripper;  // "<command> <sequence> <id>"
};

RobotLogFile read_robot_log_file(const std::filesystem::path& file) {
  RobotLogFile out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "G") {
      out.gripper.push_back(line.substr(2));
      continue;
    }
    Command c;
    s >> c.mode;
    for (std::string item; s >> item;) {
      const auto eq = item.find('=');
      c.names.push_back(item.substr(0, eq));
      c.values.push_back(std::stod(item.substr(eq + 1)));
    }
    out.joints.push_back(c);
  }
  return out;
}

// Waits up to `timeout` s for the robot to have logged `count` joint commands.
RobotLogFile wait_for_commands(const std::filesystem::path& file, size_t count, double timeout = 3) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
  RobotLogFile log = read_robot_log_file(file);
  while (log.joints.size() < count && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    log = read_robot_log_file(file);
  }
  return log;
}

std::shared_ptr<RobotPrimitives> robot() {
  auto r = std::make_shared<RobotPrimitives>();
  r->arm.joint_names = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  r->arm.natural_pose = kStart;
  return r;
}

std::shared_ptr<BottleWorld> world() {
  auto w = std::make_shared<BottleWorld>();
  BottleSpec b;
  b.paper = "compatibility";
  b.number = 1;
  w->bottles = {b};
  return w;
}

// `samples` at 100 Hz from kStart, every joint moving, the gripper closing half way.
JointTrajectory trajectory(int samples, double stroke, const ArmJoints& start = kStart) {
  JointTrajectory t;
  t.joint_names = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  t.time.resize(samples);
  t.positions.resize(samples, 7);
  t.gripper.resize(samples);
  for (int k = 0; k < samples; ++k) {
    t.time(k) = 0.01 * k;
    for (int j = 0; j < 7; ++j) t.positions(k, j) = start(j) + 0.002 * k * (j + 1) * (j % 2 ? -1 : 1);
    t.gripper(k) = k < samples / 2 ? stroke : 0.02;
    t.labels.push_back(k < samples / 2 ? "approach" : "grasp_right");
  }
  return t;
}

class RosExecutor : public ::testing::Test {
 protected:
  void SetUp() override { uri_ = pipe_test::ros_loopback_environment(); }

  void start_robot(const ArmJoints& start = kStart) {
    std::vector<std::string> argv = {PIPE_ROS_FAKE_BAXTER, robot_log_.string()};
    for (int j = 0; j < 7; ++j) {
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", start(j));
      argv.push_back(value);
    }
    robot_ = std::make_unique<pipe_test::ChildProcess>(argv);
  }

  std::shared_ptr<const ExecutionBackend> backend(nlohmann::json params = nlohmann::json::object()) {
    params["master_uri"] = uri_;
    BaxterBackend stage;
    return testing::run_stage(stage, {}, params).get<ExecutionBackend>("backend");
  }

  ExecutionRequest request(std::function<bool()> cancelled = {}) {
    return ExecutionRequest{robot_model_.get(), world_.get(), "compatibility/1", 0, kStart, nullptr, std::move(cancelled)};
  }

  pipe_test::TempDir home_;  // the robot's log
  std::string uri_;
  std::filesystem::path robot_log_ = home_ / "robot.log";
  std::shared_ptr<RobotPrimitives> robot_model_ = robot();
  std::shared_ptr<BottleWorld> world_ = world();
  std::unique_ptr<pipe_test::RosMaster> master_;
  std::unique_ptr<pipe_test::ChildProcess> robot_;
};

TEST_F(RosExecutor, RefusesToStartWithoutAMaster) {
  const auto start = Clock::now();
  try {
    backend({{"connect_timeout", 1.0}});
    FAIL() << "no error without a master";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no ROS master answers at " + uri_));
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 3.0);
}

TEST_F(RosExecutor, RefusesATrialWithoutARobot) {
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  auto b = backend({{"connect_timeout", 0.5}});
  const auto start = Clock::now();
  try {
    b->start_trial(request());
    FAIL() << "no error without a robot";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("nothing subscribes to /robot/limb/left/joint_command within 0.5 s"));
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 2.0);
}

TEST_F(RosExecutor, EveryCommandArrivesInOrderAtTheCommandedRate) {
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  start_robot();
  auto b = backend();
  std::unique_ptr<Executor> e = b->start_trial(request());
  EXPECT_LT((e->joints() - kStart).cwiseAbs().maxCoeff(), 1e-12);  // what the robot reports
  EXPECT_FALSE(e->gripper_closed());
  const JointTrajectory t = trajectory(120, robot_model_->gripper.stroke);
  const auto start = Clock::now();
  e->run(t);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  const RobotLogFile log = wait_for_commands(robot_log_, 120);
  ASSERT_EQ(log.joints.size(), 120u);
  const std::vector<std::string> names = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};
  for (size_t k = 0; k < 120; ++k) {
    ASSERT_EQ(log.joints[k].mode, 1) << "command " << k;  // POSITION_MODE
    ASSERT_EQ(log.joints[k].names, names);
    for (size_t j = 0; j < 7; ++j)
      ASSERT_EQ(log.joints[k].values[j], t.positions(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)))
          << "command " << k << " joint " << j;
  }
  ASSERT_EQ(log.gripper.size(), 1u);
  EXPECT_EQ(log.gripper[0], "grip 60 65538");  // sent with the 61st command, the first closed one
  EXPECT_TRUE(e->gripper_closed());

  // 120 samples at 100 Hz take 1.19 s.
  auto* ros_executor = dynamic_cast<BaxterRosExecutor*>(e.get());
  ASSERT_NE(ros_executor, nullptr);
  EXPECT_EQ(ros_executor->commands_sent(), 120u);
  std::printf("ros.baxter: 120 joint commands in %.3f s, %.1f Hz (commanded 100 Hz)\n", seconds, ros_executor->achieved_rate());
  EXPECT_NEAR(ros_executor->achieved_rate(), 100.0, 5.0);
  EXPECT_GT(seconds, 1.18);

  // What came back feeds the planner: the robot's wrench and its gripper reading.
  ASSERT_EQ(e->log().size(), 120u);
  EXPECT_EQ(e->log().front().label, "approach");
  EXPECT_EQ(e->log().back().label, "grasp_right");
  EXPECT_NEAR(e->log().back().time, 1.19, 1e-9);
  const auto settled = Clock::now() + std::chrono::seconds(1);
  while (Clock::now() < settled && e->observation()(2) != -20.0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const Eigen::VectorXd o = e->observation();
  EXPECT_EQ(o(2), -20.0);             // Fz of the gripping robot
  EXPECT_DOUBLE_EQ(o(6), 255.0);  // gripper reading, closed, in the recordings' units
  Eigen::Matrix<double, 1, 7> last = t.positions.row(119);
  while (Clock::now() < settled && (e->joints().transpose() - last).cwiseAbs().maxCoeff() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(e->joints().transpose(), last);  // the arm is where it was sent
  EXPECT_FALSE(e->task_complete());
}

TEST_F(RosExecutor, CancellationStopsTheArm) {
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  start_robot();
  auto b = backend();
  std::atomic<bool> cancel{false};
  std::unique_ptr<Executor> e = b->start_trial(request([&] { return cancel.load(); }));
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancel = true;
  });
  const auto start = Clock::now();
  EXPECT_THROW(e->run(trajectory(500, robot_model_->gripper.stroke)), Cancelled);
  canceller.join();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);  // not the 5 s trajectory
  RobotLogFile log = read_robot_log_file(robot_log_);
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  while ((log.joints.empty() || log.joints.back().mode != 2) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    log = read_robot_log_file(robot_log_);
  }
  ASSERT_GT(log.joints.size(), 10u);
  ASSERT_LT(log.joints.size(), 100u);
  const Command& stop = log.joints.back();
  EXPECT_EQ(stop.mode, 2);  // VELOCITY_MODE
  EXPECT_EQ(stop.values, std::vector<double>(7, 0.0));
  for (size_t k = 0; k + 1 < log.joints.size(); ++k) EXPECT_EQ(log.joints[k].mode, 1);
}

TEST_F(RosExecutor, RefusesATrajectoryThatDoesNotStartAtTheArm) {
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  start_robot();
  auto b = backend({{"max_start_error", 0.05}});
  std::unique_ptr<Executor> e = b->start_trial(request());
  JointTrajectory t = trajectory(10, robot_model_->gripper.stroke);
  t.positions.col(3).array() += 0.2;
  try {
    e->run(t);
    FAIL() << "a jump of 0.2 rad was accepted";
  } catch (const Error& err) {
    EXPECT_THAT(err.what(), HasSubstr("starts 0.200 rad from the arm's measured left_e1"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(read_robot_log_file(robot_log_).joints.empty());  // nothing was sent
}

TEST_F(RosExecutor, TaskCompleteIsTheOperatorsVerdict) {
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  start_robot();
  auto b = backend();
  std::unique_ptr<Executor> e = b->start_trial(request());
  EXPECT_FALSE(e->task_complete());
  ros::NodeHandle node;
  ros::Publisher verdict = node.advertise<std_msgs::Bool>("/pipe/task_complete", 1, true);
  std_msgs::Bool yes;
  yes.data = true;
  verdict.publish(yes);
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  while (!e->task_complete() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(e->task_complete());
}

}  // namespace
}  // namespace pipeline::rosbridge

namespace pipeline::rosbridge {
namespace {

// The backend selected in YAML: `pipe run` replays a recorded trajectory (a bag, through
// ros.read_joints) with baxter.execute on the ROS backend, and the robot receives every sample.
TEST_F(RosExecutor, BaxterExecuteRunsOnTheBackendChosenInYaml) {
  // The arm starts at the model's natural pose, where the simulated nominal re-run starts too.
  const std::string robot_file = (pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml").string();
  const auto model = pipe_test::run_pipe("exec baxter.primitives -p robot_file=" + robot_file + " -o robot=robot.json", home_.path());
  ASSERT_EQ(model.exit_code, 0) << model.output;
  std::ifstream model_file(home_ / "robot.json");
  const auto natural = nlohmann::json::parse(model_file)["arm"]["natural_pose"].get<std::vector<double>>();
  ASSERT_EQ(natural.size(), 7u);
  const ArmJoints start = Eigen::Map<const ArmJoints>(natural.data());
  master_ = std::make_unique<pipe_test::RosMaster>(uri_);
  start_robot(start);
  const JointTrajectory t = trajectory(50, robot_model_->gripper.stroke, start);
  {
    BagFile file(home_ / "recorded.bag", rosbag::bagmode::Write);
    rosbag::Bag& bag = file.get();
    write_joint_states(bag, t, RobotTopics{}, GripperDescription{}, 1.0);
  }
  std::ofstream(home_ / "live.yaml") << "pipeline: ros-live\nseed: 1\nstages:\n"
                                     << "  robot: {use: baxter.primitives, with: {robot_file: " << robot_file << "}}\n"
                                     << "  world: {use: baxter.world}\n"
                                     << "  recorded: {use: ros.read_joints, in: {robot: robot.robot}, with: {path: "
                                     << (home_ / "recorded.bag").string() << ", time_origin: 1.0}}\n"
                                     << "  live: {use: ros.baxter, with: {master_uri: '" << uri_ << "'}}\n"
                                     << "  trial:\n    use: baxter.execute\n"
                                     << "    in: {robot: robot.robot, world: world.world, trajectory: recorded.trajectory, "
                                        "backend: live.backend}\n"
                                     << "    with: {method: trajectory, trials: 1}\n";
  const auto r = pipe_test::run_pipe("run " + (home_ / "live.yaml").string() + " --no-cache", home_.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("executing on the left arm of a Baxter over ROS"));
  const RobotLogFile log = wait_for_commands(robot_log_, 50);
  ASSERT_EQ(log.joints.size(), 50u);
  for (size_t k = 0; k < 50; ++k)
    for (size_t j = 0; j < 7; ++j)
      ASSERT_EQ(log.joints[k].values[j], t.positions(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)))
          << "command " << k << " joint " << j;
  EXPECT_EQ(log.gripper, (std::vector<std::string>{"grip 25 65538"}));
}

}  // namespace
}  // namespace pipeline::rosbridge
