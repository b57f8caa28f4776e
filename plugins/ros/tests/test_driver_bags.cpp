// Bags written by another program: Python's rosbag (driver_bag.py) with the devices' drivers'
// exact message layouts, the fsr_glove definitions the glove driver declares
// (../shared/data/devices/vcla-glove/msg) and vicon_bridge's topics and tf broadcast, read
// through the stages the pipelines use. Signals are chosen so that the reader's resampling
// reproduces them exactly: forces linear in time, IMUs turning at constant rates.
#include "stages.h"

#include "error_of.h"

#include <pipe/io.h>
#include <pipe/testing.h>

#include <fsr_glove/glove.h>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_env.h"

#include <array>
#include <functional>
#include <random>

namespace pipeline::rosbridge {
namespace {

using testing::run_stage;
using ::testing::HasSubstr;

// ROS_HOME is set by test_bags.cpp's environment, of this same binary.

// Bag times are this 2017 wall-clock second plus the spec's times (driver_bag.py keeps their
// nanoseconds); the readers subtract it again (time_origin).
constexpr double kStart = 1500000000.0;

std::string message_dirs() {
  return " --msg fsr_glove=" + (pipe_test::shared_dir() / "data" / "devices" / "vcla-glove" / "msg").string() +
         " --msg std_msgs=/usr/share/std_msgs/msg --msg geometry_msgs=/usr/share/geometry_msgs/msg" +
         " --msg sensor_msgs=/usr/share/sensor_msgs/msg --msg tf2_msgs=" +
         (pipe_test::source_dir() / "plugins" / "ros" / "msg" / "tf2_msgs").string();
}

std::string script() { return "/usr/bin/python3 " + (pipe_test::source_dir() / "plugins" / "ros" / "tests" / "driver_bag.py").string(); }

std::filesystem::path write_with_python(const nlohmann::json& spec, const std::filesystem::path& bag,
                                        const std::string& extra_msg_dirs = "") {
  const auto spec_file = bag.parent_path() / (bag.stem().string() + ".json");
  io::write_json(spec_file, spec);
  const auto r = pipe_test::run_command(script() + " " + spec_file.string() + " " + bag.string() + message_dirs() +
                                        extra_msg_dirs + " 2>&1");
  if (r.exit_code != 0) throw Error("driver_bag.py failed: " + r.output);
  return bag;
}

// Sensor s reads 0.2 s + 0.5 N/s * t (t from the start); the driver copies 20, 21 into 24, 25.
double force_at(int sensor, double t) {
  const int wired = sensor == 24 ? 20 : sensor == 25 ? 21 : sensor;
  return 0.2 * wired + 0.5 * t;
}

// IMU i turns at its own constant rate about its own axis.
Eigen::Quaterniond imu_at(int imu, double t) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.3 * imu, 2.0 - 0.1 * imu).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + 0.05 * imu + (0.8 + 0.1 * imu) * t, axis));
}

std::vector<double> jittered(double start, double period, double jitter, double end, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, jitter);
  std::vector<double> t;
  for (double x = start; x < end; x += period + u(rng)) t.push_back(x);
  return t;
}

// The glove driver's two topics over 4 s: forces stamped when built and received 0.5-2 ms later,
// as fast as the ADC scan goes (10-18 ms); orientations every 20 ms (+ up to 3 ms), unstamped.
// Both signals are functions of the receive time, the clock the reader uses.
nlohmann::json driver_glove_spec() {
  nlohmann::json force{{"topic", "/force_msg"}}, poses{{"topic", "/tac_glove_imutracker_raw"}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> latency(0.0005, 0.002);
  for (double r : jittered(0.003, 0.010, 0.008, 4.0, 1)) {
    force["receive"].push_back(r);
    force["stamp"].push_back(r - latency(rng));
    nlohmann::json v = nlohmann::json::array();
    for (int s = 0; s < GloveLayout::kForceSensors; ++s) v.push_back(force_at(s, r));
    force["values"].push_back(v);
  }
  for (double r : jittered(0.011, 0.020, 0.003, 4.0, 2)) {
    poses["receive"].push_back(r);
    nlohmann::json qs = nlohmann::json::array();
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      const Eigen::Quaterniond q = imu_at(i, r);
      qs.push_back({q.x(), q.y(), q.z(), q.w()});
    }
    poses["quaternions"].push_back(qs);
  }
  return {{"origin", kStart}, {"force", force}, {"poses", poses}};
}

void expect_signals(const GloveRecording& g, double quaternion_tolerance) {
  ASSERT_GT(g.time.size(), 150);
  for (Eigen::Index k = 0; k < g.time.size(); ++k) {
    const double t = g.time(k);
    for (int s = 0; s < GloveLayout::kForceSensors; ++s)
      ASSERT_NEAR(g.voltages(k, s), force_at(s, t), 3e-6) << "frame " << k << ", sensor " << s;  // float32 of <= 7 N
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      const Eigen::Quaterniond q = imu_at(i, t);
      const Eigen::Vector4d got = g.quaternions.block<1, 4>(k, 4 * i).transpose();
      const Eigen::Vector4d want(q.w(), q.x(), q.y(), q.z());
      const double d = std::min((got - want).norm(), (got + want).norm());  // q and -q are one rotation
      ASSERT_LT(d, quaternion_tolerance) << "frame " << k << ", IMU " << i;
    }
  }
}

TEST(DriverBags, GloveDriversTopicsReadOntoOneClock) {
  pipe_test::TempDir tmp;
  const auto bag = write_with_python(driver_glove_spec(), tmp / "demo.bag");
  ReadGlove reader;
  auto result = run_stage(reader, {}, {{"path", bag.string()}, {"time_origin", kStart}});  // defaults: the driver's topics
  const auto streams = result.get<GloveStreams>("streams");
  ASSERT_EQ(streams->recordings.size(), 1u);
  const GloveRecording& g = streams->recordings[0];
  EXPECT_EQ(g.id, "demo");
  EXPECT_EQ(g.force_unit, ForceUnit::firmware);
  // 50 Hz from the later first message (the IMU's at 11 ms) to the earlier last one.
  EXPECT_NEAR(g.time(0), 0.011, 1e-9);
  EXPECT_NEAR(g.time(1) - g.time(0), 0.02, 1e-9);
  expect_signals(g, 1e-8);
  for (Eigen::Index k = 0; k < g.time.size(); ++k) {
    EXPECT_EQ(g.voltages(k, 24), g.voltages(k, 20));  // the wiring copy comes through as published
    EXPECT_EQ(g.voltages(k, 25), g.voltages(k, 21));
  }
  const auto report = result.get<Table>("resampling");
  EXPECT_EQ(report->numbers("dropped")[0], 0);
  EXPECT_NEAR(report->numbers("force_rate")[0], 1 / 0.014, 4);  // 10-18 ms apart
  EXPECT_NEAR(report->numbers("imu_rate")[0], 1 / 0.0215, 1);   // 20-23 ms apart
  // Each frame combines a force sample at most 9 ms and an IMU sample at most 11.5 ms away.
  EXPECT_GT(report->numbers("skew_mean")[0], 0.001);
  EXPECT_LT(report->numbers("skew_max")[0], 0.0205);

  // The tracker's header is empty: its stamps are no clock.
  EXPECT_THAT(error_of([&] { run_stage(reader, {}, {{"path", bag.string()}, {"clock", "header"}}); }),
              HasSubstr("topic '/tac_glove_imutracker_raw', message 0: header stamp unset"));

  // The nearest sample instead: every value is one the driver published.
  auto nearest = run_stage(reader, {}, {{"path", bag.string()}, {"time_origin", kStart}, {"method", "nearest"}, {"rate", 25.0}});
  const GloveRecording& n = nearest.get<GloveStreams>("streams")->recordings[0];
  EXPECT_NEAR(n.time(1) - n.time(0), 0.04, 1e-9);
  for (Eigen::Index k = 0; k < n.time.size(); ++k) {
    const double at_sample = n.voltages(k, 0) / 0.5;  // sensor 0 reads 0.5 N/s * t
    EXPECT_LT(std::abs(at_sample - n.time(k)), 0.0091) << "frame " << k;  // a published sample at most 9 ms away
  }
}

TEST(DriverBags, PerImuTopicsOfSensorImu) {
  // Another IMU driver: one sensor_msgs/Imu topic per IMU, stamped, each at its own phase; the
  // header clock puts them on the IMUs' own times.
  pipe_test::TempDir tmp;
  nlohmann::json spec = driver_glove_spec();
  spec.erase("poses");
  spec["force"]["receive"] = spec["force"]["stamp"];  // stamps for the header clock, functions of them
  for (size_t k = 0; k < spec["force"]["stamp"].size(); ++k)
    for (int s = 0; s < GloveLayout::kForceSensors; ++s)
      spec["force"]["values"][k][static_cast<size_t>(s)] = force_at(s, spec["force"]["stamp"][k].get<double>());
  std::vector<std::string> topics;
  for (int i = 0; i < GloveLayout::kImus; ++i) {
    const std::string topic = std::string("/glove/imu/") + GloveLayout::kLinks[static_cast<size_t>(i)];
    topics.push_back(topic);
    nlohmann::json imu{{"topic", topic}};
    for (double t : jittered(0.001 * i, 0.01, 0.002, 4.0, 20 + static_cast<unsigned>(i))) {
      const Eigen::Quaterniond q = imu_at(i, t);
      imu["stamp"].push_back(t);
      imu["receive"].push_back(t + 0.001);
      imu["quaternions"].push_back({q.x(), q.y(), q.z(), q.w()});
    }
    spec["imus"].push_back(imu);
  }
  const auto bag = write_with_python(spec, tmp / "imus.bag");
  ReadGlove reader;
  auto result = run_stage(reader, {}, {{"path", bag.string()}, {"time_origin", kStart}, {"clock", "header"}, {"imu_topics", topics}});
  expect_signals(result.get<GloveStreams>("streams")->recordings.at(0), 1e-8);

  EXPECT_THAT(error_of([&] {
                run_stage(reader, {}, {{"path", bag.string()}, {"imu_topics", std::vector<std::string>(topics.begin(), topics.begin() + 3)}});
              }),
              HasSubstr("3 IMU topics given, the glove has 15 IMUs"));
}

TEST(DriverBags, EarlierPipeBagsReadAsVolts) {
  // pipe's earlier writer used glove_msgs/Glove (same md5 as fsr_glove/glove) for the voltages.
  pipe_test::TempDir tmp;
  std::filesystem::create_directories(tmp / "glove_msgs");
  io::write_file_atomic(tmp / "glove_msgs" / "Glove.msg", "Header header\nSegment[9] segments\n");
  io::write_file_atomic(tmp / "glove_msgs" / "Segment.msg", "float32[4] force\n");
  nlohmann::json spec = driver_glove_spec();
  spec["force"]["type"] = "glove_msgs/Glove";
  spec["force"]["segment_type"] = "glove_msgs/Segment";
  const auto bag = write_with_python(spec, tmp / "old.bag", " --msg glove_msgs=" + (tmp / "glove_msgs").string());
  ReadGlove reader;
  const auto g = run_stage(reader, {}, {{"path", bag.string()}}).get<GloveStreams>("streams");
  EXPECT_EQ(g->recordings.at(0).force_unit, ForceUnit::volts);
}

TEST(DriverBags, TheGloveMessageIsTheDriversToTheMd5) {
  const auto r = pipe_test::run_command(script() + " --md5 fsr_glove/glove" + message_dirs() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, std::string(ros::message_traits::md5sum<fsr_glove::glove>()) + "\n");
}

// vicon_bridge over 2 s at 100 Hz: wrist, bottle and lid; the lid occluded (not published) for
// frames 50-52. Poses as [x, y, z, qx, qy, qz, qw].
std::vector<double> body_pose(int body, int frame) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.01 * frame * (body + 1), Eigen::Vector3d::UnitZ()));
  return {0.1 * body + 0.001 * frame, -0.2, 0.05 * body, q.x(), q.y(), q.z(), q.w()};
}
const std::array<const char*, 3> kBodies = {"wrist", "bottle", "lid"};
bool occluded(int body, int frame) { return body == 2 && frame >= 50 && frame <= 52; }

nlohmann::json vicon_spec(bool topics, bool tf) {
  nlohmann::json spec{{"origin", kStart}};
  nlohmann::json frames{{"topic", "/tf"}};
  for (int f = 0; f < 200; ++f) {
    const double t = 0.01 * f;
    frames["stamp"].push_back(t);
    frames["receive"].push_back(t + 0.004);
    nlohmann::json transforms = nlohmann::json::array();
    transforms.push_back({{"child", "left_hand"}, {"pose", {0, 0, 1, 0, 0, 0, 1}}});  // the robot's tree, not Vicon's
    for (int b = 0; b < 3; ++b)
      if (!occluded(b, f)) transforms.push_back({{"child", std::string("vicon/") + kBodies[b] + "/" + kBodies[b]}, {"pose", body_pose(b, f)}});
    frames["frames"].push_back(transforms);
  }
  if (tf) spec["tf"] = frames;
  if (topics)
    for (int b = 0; b < 3; ++b) {
      const std::string name = std::string("vicon/") + kBodies[b] + "/" + kBodies[b];
      nlohmann::json body{{"topic", "/" + name}, {"child", name}};
      for (int f = 0; f < 200; ++f) {
        if (occluded(b, f)) continue;
        body["stamp"].push_back(0.01 * f);
        body["receive"].push_back(0.01 * f + 0.004);
        body["poses"].push_back(body_pose(b, f));
      }
      spec["vicon"].push_back(body);
    }
  return spec;
}

void expect_vicon(const MocapRecording& r) {
  ASSERT_EQ(r.time.size(), 200);
  ASSERT_EQ(r.bodies.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    const RigidBodyTrack& t = r.body(kBodies[b]);
    for (int f = 0; f < 200; ++f) {
      EXPECT_NEAR(r.time(f), 0.01 * f, 1e-9);
      ASSERT_EQ(t.valid[static_cast<size_t>(f)], !occluded(b, f)) << kBodies[b] << " frame " << f;
      if (occluded(b, f)) continue;
      const std::vector<double> p = body_pose(b, f);
      EXPECT_EQ(t.position.row(f), Eigen::RowVector3d(p[0], p[1], p[2]));
      EXPECT_EQ(t.orientation.row(f), Eigen::RowVector4d(p[6], p[3], p[4], p[5]));
    }
  }
}

TEST(DriverBags, ViconBridgeTopicsAndTfReadAlike) {
  pipe_test::TempDir tmp;
  const auto both = write_with_python(vicon_spec(true, true), tmp / "both.bag");
  const auto tf_only = write_with_python(vicon_spec(false, true), tmp / "tf_only.bag");
  ReadVicon reader;
  const auto read = [&](const std::filesystem::path& bag, const std::string& source) {
    return run_stage(reader, {}, {{"path", bag.string()}, {"time_origin", kStart}, {"max_gap", 0.0}, {"source", source}})
        .get<MocapRecordings>("recordings")
        ->recordings.at(0);
  };
  expect_vicon(read(both, "auto"));     // the per-body topics
  expect_vicon(read(tf_only, "auto"));  // tf, as nothing else is there
  expect_vicon(read(both, "tf"));

  const std::string e = error_of([&] {
    run_stage(reader, {}, {{"path", tf_only.string()}, {"bodies", {"wrist", "elbow"}}});
  });
  EXPECT_THAT(e, HasSubstr("topic '/tf' has no transform to 'vicon/elbow/elbow'"));
  EXPECT_THAT(e, HasSubstr("'vicon/wrist/wrist'"));
  EXPECT_THAT(e, HasSubstr("'left_hand'"));
  EXPECT_THAT(error_of([&] { run_stage(reader, {}, {{"path", tf_only.string()}, {"source", "topics"}}); }),
              HasSubstr("no geometry_msgs/TransformStamped topics under '/vicon'"));
}

}  // namespace
}  // namespace pipeline::rosbridge
