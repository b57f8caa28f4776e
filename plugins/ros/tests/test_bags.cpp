// Bag round trips of every type through the stages, bags with missing or mistyped topics, the
// generated messages' md5 sums, and `rosbag info` on what we write.
#include "stages.h"

#include "glove_bag.h"
#include "robot_bag.h"
#include "error_of.h"
#include "ros_master.h"
#include "vicon_bag.h"

#include <pipe/testing.h>

#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndpointState.h>
#include <baxter_core_msgs/JointCommand.h>
#include <fsr_glove/glove.h>
#include <geometry_msgs/PoseArray.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_env.h"

#include <functional>
#include <random>

namespace pipeline::rosbridge {
namespace {

using testing::run_stage;
using ::testing::HasSubstr;

// Opening a bag runs rospack (rosbag's plugin loader), which caches under ROS_HOME: keep it in a
// temporary directory, never the home directory.
struct RosHome : ::testing::Environment {
  void SetUp() override { pipe_test::ros_loopback_environment(); }
};
[[maybe_unused]] ::testing::Environment* const ros_home = ::testing::AddGlobalTestEnvironment(new RosHome);

// A recording as the glove driver's bags hold it: the firmware law's output, at 40 Hz (the simulator's rate).
GloveRecording glove_recording(const std::string& id, int frames, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 12.0), n(-1, 1);
  GloveRecording r;
  r.id = id;
  r.info = {{"bottle", "bottle2"}, {"strategy", "pinch"}};
  r.force_unit = ForceUnit::firmware;
  r.time.resize(frames);
  r.voltages.resize(frames, GloveLayout::kForceSensors);
  r.quaternions.resize(frames, 4 * GloveLayout::kImus);
  for (int k = 0; k < frames; ++k) {
    r.time(k) = 0.025 * k;
    for (int s = 0; s < GloveLayout::kForceSensors; ++s) r.voltages(k, s) = u(rng);
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      Eigen::Vector4d q(n(rng), n(rng), n(rng), n(rng));
      r.quaternions.block<1, 4>(k, 4 * i) = q.normalized().transpose();
    }
  }
  const double end = r.time(frames - 1);  // two adjoining actions, a pause, one to the end
  r.segments = {{"approach", 0.0, 0.4 * end}, {"grasp_right", 0.4 * end, 0.7 * end}, {"twist", 0.8 * end, end}};
  return r;
}

// Read back at the rate written, nearest sample: every frame as it went in.
const nlohmann::json kSameClock = {{"rate", 40.0}, {"method", "nearest"}};

void expect_same_recording(const GloveRecording& a, const GloveRecording& b) {
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.info, a.info);
  EXPECT_EQ(b.force_unit, ForceUnit::firmware);
  ASSERT_EQ(b.time.size(), a.time.size());
  EXPECT_LT((b.time - a.time).cwiseAbs().maxCoeff(), 2e-9);                  // nanosecond receive times
  EXPECT_LT((b.quaternions - a.quaternions).cwiseAbs().maxCoeff(), 1e-15);   // float64 on the wire
  EXPECT_LT((b.voltages - a.voltages).cwiseAbs().maxCoeff(), 12 * 6e-8);     // float32 on the wire
  ASSERT_EQ(b.segments.size(), a.segments.size());
  for (size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_EQ(b.segments[s].action, a.segments[s].action);
    EXPECT_NEAR(b.segments[s].t_begin, a.segments[s].t_begin, 2e-9);
    EXPECT_NEAR(b.segments[s].t_end, a.segments[s].t_end, 2e-9);
  }
}

MocapRecording mocap_recording(const std::string& id, int frames) {
  MocapRecording r;
  r.id = id;
  r.time = Eigen::VectorXd::LinSpaced(frames, 10.0, 10.0 + 0.01 * (frames - 1));
  for (const std::string name : {"wrist", "bottle", "Lid:cap"}) {
    RigidBodyTrack t;
    t.name = name;
    t.position.resize(frames, 3);
    t.orientation.resize(frames, 4);
    t.valid.assign(static_cast<size_t>(frames), true);
    for (int k = 0; k < frames; ++k) {
      t.position.row(k) << 0.1 * k, name.size() * 0.01, -0.002 * k;
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.05 * k + static_cast<double>(name.size()), Eigen::Vector3d(1, 2, 3).normalized()));
      t.orientation.row(k) << q.w(), q.x(), q.y(), q.z();
    }
    r.bodies.push_back(t);
  }
  // The lid is occluded for three frames (filled with max_gap >= 0.04 s) and at the end (never filled).
  for (int k : {5, 6, 7, frames - 1}) r.bodies[2].valid[static_cast<size_t>(k)] = false;
  return r;
}

// A robot log like robot/*.csv: 100 Hz, label changes, the gripper closing.
Table robot_log(const std::vector<std::string>& actions, int rows_per_action) {
  std::vector<double> time, grip;
  std::vector<std::vector<double>> w(6);
  std::vector<std::string> label;
  int row = 0;
  for (const auto& a : actions)
    for (int i = 0; i < rows_per_action; ++i, ++row) {
      time.push_back(1499557812.435756 + 0.01 * row);
      for (int c = 0; c < 6; ++c) w[static_cast<size_t>(c)].push_back(std::sin(0.1 * row + c) * (c < 3 ? 8 : 0.5));
      grip.push_back(a == "approach" ? 12 : 200 + (row % 3));
      label.push_back(a);
    }
  Table t;
  t.add("time", time);
  const char* names[6] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};
  for (int c = 0; c < 6; ++c) t.add(names[c], w[static_cast<size_t>(c)]);
  t.add("gripper", grip).add("action", label);
  return t;
}

std::filesystem::path write_bags(const testing::Inputs& inputs, const std::filesystem::path& dir, nlohmann::json params = {}) {
  WriteBag writer;
  if (params.is_null()) params = nlohmann::json::object();
  params["output_dir"] = dir.string();
  return run_stage(writer, inputs, params).get<Path>("directory")->path;
}

TEST(RosBags, GloveStreamsRoundTripInTheDriversLayout) {
  pipe_test::TempDir tmp;
  std::mt19937_64 rng(3);
  auto in = std::make_shared<GloveStreams>();
  in->recordings = {glove_recording("demo_a", 60, rng), glove_recording("demo_b", 7, rng)};
  const auto dir = write_bags({{"streams", {in}}}, tmp.path());
  ASSERT_TRUE(std::filesystem::exists(dir / "demo_a.bag"));
  {
    BagReader bag(dir / "demo_a.bag");
    EXPECT_EQ(bag.type("/force_msg"), "fsr_glove/glove");
    EXPECT_EQ(bag.type("/tac_glove_imutracker_raw"), "geometry_msgs/PoseArray");
    size_t unstamped = 0;
    bag.each<geometry_msgs::PoseArray>("/tac_glove_imutracker_raw", [&](const geometry_msgs::PoseArray& m, const ros::Time&) {
      unstamped += m.header.stamp.isZero() && m.header.frame_id.empty();
    });
    EXPECT_EQ(unstamped, 60u);  // as the driver's IMU tracker publishes them
  }
  ReadGlove reader;
  auto result = run_stage(reader, {{"bags", {std::make_shared<Path>(dir)}}}, kSameClock);
  auto out = result.get<GloveStreams>("streams");
  ASSERT_EQ(out->recordings.size(), 2u);
  for (size_t i = 0; i < 2; ++i) expect_same_recording(in->recordings[i], out->recordings[i]);
  auto report = result.get<Table>("resampling");
  EXPECT_EQ(report->strings("recording"), (std::vector<std::string>{"demo_a", "demo_b"}));
  EXPECT_EQ(report->numbers("frames"), (std::vector<double>{60, 7}));
  EXPECT_NEAR(report->numbers("force_rate")[0], 40, 1e-6);
  EXPECT_NEAR(report->numbers("imu_rate")[0], 40, 1e-6);
  EXPECT_LT(report->numbers("skew_max")[0], 1e-9);  // written on one clock
}

TEST(RosBags, VoltStreamsAreRefused) {
  // The driver publishes the firmware law's output, never the divider voltages.
  pipe_test::TempDir tmp;
  std::mt19937_64 rng(4);
  auto in = std::make_shared<GloveStreams>();
  in->recordings = {glove_recording("raw", 20, rng)};
  in->recordings[0].force_unit = ForceUnit::volts;
  EXPECT_THAT(error_of([&] { write_bags({{"streams", {in}}}, tmp.path()); }),
              HasSubstr("glove recording 'raw' holds volts and the glove driver's bags hold the firmware law's output"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

TEST(RosBags, MocapRoundTripAndGapFilling) {
  pipe_test::TempDir tmp;
  auto in = std::make_shared<MocapRecordings>();
  in->recordings = {mocap_recording("demo_a", 20)};
  const auto dir = write_bags({{"mocap", {in}}}, tmp.path(), {{"time_origin", 0.0}});
  ReadVicon reader;
  auto exact = run_stage(reader, {}, {{"path", dir.string()}, {"max_gap", 0.0}}).get<MocapRecordings>("recordings");
  ASSERT_EQ(exact->recordings.size(), 1u);
  const MocapRecording &a = in->recordings[0], &b = exact->recordings[0];
  EXPECT_LT((b.time - a.time).cwiseAbs().maxCoeff(), 1e-8);
  ASSERT_EQ(b.bodies.size(), 3u);
  for (const RigidBodyTrack& t : a.bodies) {
    const RigidBodyTrack& u = b.body(t.name);  // names survive the topic mapping, "Lid:cap" too
    EXPECT_EQ(u.valid, t.valid) << t.name;
    for (Eigen::Index k = 0; k < a.time.size(); ++k) {
      if (!t.valid[static_cast<size_t>(k)]) continue;
      EXPECT_EQ(u.position.row(k), t.position.row(k)) << t.name << " frame " << k;
      EXPECT_EQ(u.orientation.row(k), t.orientation.row(k)) << t.name << " frame " << k;
    }
  }
  auto filled = run_stage(reader, {}, {{"path", dir.string()}, {"max_gap", 0.05}}).get<MocapRecordings>("recordings");
  const RigidBodyTrack& lid = filled->recordings[0].body("Lid:cap");
  EXPECT_TRUE(lid.valid[5] && lid.valid[6] && lid.valid[7]);
  EXPECT_FALSE(lid.valid[19]);  // a gap at the end stays open
  EXPECT_NEAR(lid.position(6, 0), a.body("Lid:cap").position(6, 0), 1e-12);  // linear motion: lerp is exact
  const Eigen::Vector4d q = lid.orientation.row(6), truth = a.body("Lid:cap").orientation.row(6);
  EXPECT_LT((q - truth).norm(), 1e-12);  // constant-rate rotation: slerp is exact

  auto only = run_stage(reader, {}, {{"path", dir.string()}, {"bodies", {"wrist"}}}).get<MocapRecordings>("recordings");
  ASSERT_EQ(only->recordings[0].bodies.size(), 1u);
  EXPECT_EQ(only->recordings[0].bodies[0].name, "wrist");
}

TEST(RosBags, RobotLogRoundTripAndActionInstances) {
  pipe_test::TempDir tmp;
  auto log = std::make_shared<Table>(robot_log({"approach", "grasp_right", "twist", "pull"}, 5));
  const auto dir = write_bags({{"log", {log}}}, tmp.path(), {{"robot_bag", "bottle64_1"}});
  ASSERT_TRUE(std::filesystem::exists(dir / "bottle64_1.bag"));
  ReadRobot reader;
  auto result = run_stage(reader, {}, {{"path", (dir / "bottle64_1.bag").string()}});
  auto back = result.get<Table>("log");
  ASSERT_EQ(back->rows(), log->rows());
  for (const char* c : {"time", "Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"})
    for (size_t i = 0; i < log->rows(); ++i)
      EXPECT_NEAR(back->numbers(c)[i], log->numbers(c)[i], std::string(c) == "time" ? 3e-7 : 0) << c << " row " << i;
  EXPECT_EQ(back->strings("action"), log->strings("action"));
  EXPECT_EQ(back->strings("trial"), std::vector<std::string>(log->rows(), "bottle64_1.bag"));

  // nn.read_robot's instances: post-condition = first row of the next action, the last row at the end.
  auto s = result.get<Table>("samples");
  ASSERT_EQ(s->rows(), 4u);
  EXPECT_EQ(s->strings("action"), (std::vector<std::string>{"approach", "grasp_right", "twist", "pull"}));
  EXPECT_EQ(s->strings("next_action"), (std::vector<std::string>{"grasp_right", "twist", "pull", "end"}));
  for (size_t k = 0; k < 4; ++k) {
    const size_t post = k < 3 ? 5 * (k + 1) : 19;
    EXPECT_EQ(s->numbers("Fz")[k], log->numbers("Fz")[post]) << k;
    EXPECT_EQ(s->numbers("gripper")[k], log->numbers("gripper")[post]) << k;
  }
}

TEST(RosBags, RobotLogFromEndpointStateAsBaxterPublishesIt) {
  // Baxter publishes the wrist wrench inside baxter_core_msgs/EndpointState; the reader takes it
  // as well as WrenchStamped. State heard before the first wrench, as the original recorder needs.
  pipe_test::TempDir tmp;
  {
    BagFile file(tmp / "trial.bag", rosbag::bagmode::Write);
    rosbag::Bag& bag = file.get();
    std_msgs::String label;
    label.data = "approach";
    bag.write("/execution_status", ros::Time(100.0), label);
    sensor_msgs::JointState g;
    g.header.stamp = ros::Time(100.0);
    g.name = {"left_gripper"};
    g.position = {12};
    bag.write("/robot/joint_states", ros::Time(100.0), g);
    for (int i = 0; i < 3; ++i) {
      baxter_core_msgs::EndpointState e;
      e.header.stamp = ros::Time(100.0 + 0.01 * i);
      e.wrench.force.z = -1.5 * i;
      e.wrench.torque.x = 0.25;
      bag.write("/robot/limb/left/endpoint_state", e.header.stamp, e);
    }
  }
  RobotTopics topics;
  RobotLog log = read_robot_log(tmp / "trial.bag", topics, 100.0);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_NEAR(log[2].time, 0.02, 1e-9);
  EXPECT_EQ(log[2].wrench(2), -3.0);
  EXPECT_EQ(log[2].wrench(3), 0.25);
  EXPECT_EQ(log[2].gripper, 12);
  EXPECT_EQ(log[2].action, "approach");
}

TEST(RosBags, JointTrajectoryRoundTrip) {
  pipe_test::TempDir tmp;
  auto robot = std::make_shared<RobotPrimitives>();
  robot->arm.joint_names = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  auto traj = std::make_shared<JointTrajectory>();
  traj->joint_names = robot->arm.joint_names;
  const int n = 30;
  traj->time = Eigen::VectorXd::LinSpaced(n, 0.0, 0.29);
  traj->positions.resize(n, 7);
  traj->gripper.resize(n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 7; ++j) traj->positions(k, j) = 0.1 * j + 0.01 * k;
    traj->gripper(k) = k < 15 ? robot->gripper.stroke : 0.03;
    traj->labels.push_back(k < 15 ? "approach" : "grasp_right");
  }
  const auto dir = write_bags({{"trajectory", {traj}}, {"robot", {robot}}}, tmp.path(), {{"time_origin", 50.0}});
  ReadJoints reader;
  auto back = run_stage(reader, {{"robot", {robot}}}, {{"path", (dir / "robot.bag").string()}, {"time_origin", 50.0}})
                  .get<JointTrajectory>("trajectory");
  ASSERT_EQ(back->samples(), n);
  EXPECT_LT((back->time - traj->time).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(back->positions, traj->positions);
  EXPECT_LT((back->gripper - traj->gripper).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(back->labels, traj->labels);
  EXPECT_EQ(back->joint_names, traj->joint_names);
}

TEST(RosBags, MissingTopicsAreNamed) {
  pipe_test::TempDir tmp;
  auto mocap = std::make_shared<MocapRecordings>();
  mocap->recordings = {mocap_recording("only_vicon", 5)};
  const auto dir = write_bags({{"mocap", {mocap}}}, tmp.path());
  const std::string bag = (dir / "only_vicon.bag").string();

  ReadGlove glove;
  const std::string g = error_of([&] { run_stage(glove, {}, {{"path", bag}}); });
  EXPECT_THAT(g, HasSubstr(bag));
  EXPECT_THAT(g, HasSubstr("missing topics '/force_msg', '/tac_glove_imutracker_raw'"));
  EXPECT_THAT(g, HasSubstr("/vicon/wrist/wrist (geometry_msgs/TransformStamped)"));  // what the bag has

  ReadRobot robot;
  const std::string r = error_of([&] { run_stage(robot, {}, {{"path", bag}}); });
  EXPECT_THAT(r, HasSubstr("'/robot/limb/left/endpoint_state', '/robot/joint_states', '/execution_status'"));

  ReadVicon vicon;
  const std::string v = error_of([&] { run_stage(vicon, {}, {{"path", bag}, {"bodies", {"wrist", "elbow"}}}); });
  EXPECT_THAT(v, HasSubstr("missing topic '/vicon/elbow/elbow'"));
}

TEST(RosBags, WrongMessageTypeIsNamed) {
  pipe_test::TempDir tmp;
  {
    BagFile file(tmp / "typo.bag", rosbag::bagmode::Write);
    rosbag::Bag& bag = file.get();
    std_msgs::String s;
    bag.write("/force_msg", ros::Time(1.0), s);
    bag.write("/tac_glove_imutracker_raw", ros::Time(1.0), s);
  }
  ReadGlove glove;
  const std::string e = error_of([&] { run_stage(glove, {}, {{"path", (tmp / "typo.bag").string()}}); });
  EXPECT_THAT(e, HasSubstr("topic '/force_msg' holds std_msgs/String"));
  EXPECT_THAT(e, HasSubstr("expected fsr_glove/glove (md5 05571a01c88bd8ba24c799fa3263a303)"));
}

TEST(RosBags, BadInputIsNamedAndLeavesNoBag) {
  pipe_test::TempDir tmp;
  std::mt19937_64 rng(6);
  auto in = std::make_shared<GloveStreams>();
  in->recordings = {glove_recording("overlap", 8, rng)};
  in->recordings[0].segments[1].t_begin = 0.0;  // grasp_right starts before approach ends
  const std::string e = error_of([&] { write_bags({{"streams", {in}}}, tmp.path()); });
  EXPECT_THAT(e, HasSubstr("glove recording 'overlap', segment 1 (grasp_right"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));  // neither a bag nor a partial one
}

TEST(RosBags, GeneratedMessagesCarryTheUpstreamMd5Sums) {
  // The glove driver's fsr_glove/glove as genmsg computes it from the driver's definition (the
  // Python-written bags of test_driver_bags check it against genmsg itself), tf2_msgs' TFMessage.
  EXPECT_STREQ(ros::message_traits::md5sum<fsr_glove::glove>(), "05571a01c88bd8ba24c799fa3263a303");
  EXPECT_STREQ(ros::message_traits::datatype<fsr_glove::glove>(), "fsr_glove/glove");
  EXPECT_STREQ(ros::message_traits::md5sum<tf2_msgs::TFMessage>(), "94810edda583a504dfda3829e70d7eec");
  // The values of baxter_common's baxter_core_msgs, as a real Baxter checks them on connection.
  EXPECT_STREQ(ros::message_traits::md5sum<baxter_core_msgs::JointCommand>(), "19bfec8434dd568ab3c633d187c36f2e");
  EXPECT_STREQ(ros::message_traits::md5sum<baxter_core_msgs::EndEffectorCommand>(), "c003234e90416f2ca02ac7837c42cbb7");
  EXPECT_STREQ(ros::message_traits::md5sum<baxter_core_msgs::EndpointState>(), "44bea01d596ff699fa1447bec34167ac");
  EXPECT_EQ(baxter_core_msgs::JointCommand::POSITION_MODE, 1);
  EXPECT_EQ(baxter_core_msgs::JointCommand::VELOCITY_MODE, 2);
  EXPECT_EQ(baxter_core_msgs::JointCommand::TORQUE_MODE, 3);
  EXPECT_EQ(baxter_core_msgs::JointCommand::RAW_POSITION_MODE, 4);
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_GRIP, "grip");
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_RELEASE, "release");
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_GO, "go");
  EXPECT_EQ(baxter_core_msgs::EndEffectorCommand::CMD_CALIBRATE, "calibrate");
}

TEST(RosBags, RosbagInfoOpensWhatWeWrite) {
  if (!std::filesystem::exists("/usr/bin/rosbag")) GTEST_SKIP() << "rosbag (python3-rosbag) is not installed";
  pipe_test::TempDir tmp;
  std::mt19937_64 rng(5);
  auto glove = std::make_shared<GloveStreams>();
  glove->recordings = {glove_recording("demo", 12, rng)};
  auto mocap = std::make_shared<MocapRecordings>();
  mocap->recordings = {mocap_recording("demo", 12)};
  auto log = std::make_shared<Table>(robot_log({"approach", "push"}, 3));
  const auto dir = write_bags({{"streams", {glove}}, {"mocap", {mocap}}, {"log", {log}}}, tmp.path());
  for (const char* bag : {"demo.bag", "robot.bag"}) {
    const auto r = pipe_test::run_command("env ROS_HOME=" + (tmp / "ros_home").string() + " /usr/bin/rosbag info " +
                                          (dir / bag).string() + " 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    if (std::string(bag) == "demo.bag") {
      EXPECT_THAT(r.output, HasSubstr("fsr_glove/glove"));
      EXPECT_THAT(r.output, HasSubstr("/tac_glove_imutracker_raw"));
      EXPECT_THAT(r.output, HasSubstr("/vicon/Lid/cap"));
      EXPECT_THAT(r.output, ::testing::ContainsRegex("messages: +62"));  // 12 + 12 glove, 12 + 12 + 8 vicon, 5 status, 1 info
    } else {
      EXPECT_THAT(r.output, HasSubstr("geometry_msgs/WrenchStamped"));
      EXPECT_THAT(r.output, HasSubstr("sensor_msgs/JointState"));
    }
  }
}

}  // namespace
}  // namespace pipeline::rosbridge
