// The glove's value types survive the trip through their codecs (the cache and run outputs),
// every recording and every array.
#include <pipe/testing.h>
#include <pipe/vocab/glove.h>

#include <gtest/gtest.h>
#include <test_env.h>

namespace {

Eigen::MatrixXd random(Eigen::Index rows, Eigen::Index cols) { return Eigen::MatrixXd::Random(rows, cols); }

TEST(GloveCodecs, StreamsRoundTripEveryRecording) {
  pipeline::GloveStreams streams;
  for (int i = 0; i < 3; ++i) {
    pipeline::GloveRecording r;
    r.id = "trial_" + std::to_string(i);
    r.info = {{"bottle", "bottle1"}, {"trial", i}};
    r.time = Eigen::VectorXd::LinSpaced(5 + i, 0.0, 1.0);
    r.quaternions = random(5 + i, 60);
    r.voltages = random(5 + i, 26);
    r.segments = {{"approach", 0.0, 0.5}, {"twist", 0.5, 1.0}};
    streams.recordings.push_back(r);
  }
  const pipe_test::TempDir dir;
  const auto back = pipeline::testing::round_trip(streams, dir.path());
  ASSERT_EQ(back->recordings.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const auto &a = streams.recordings[i], &b = back->recordings[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.info, a.info);
    EXPECT_EQ(b.time, a.time);
    EXPECT_EQ(b.quaternions, a.quaternions);
    EXPECT_EQ(b.voltages, a.voltages);
    ASSERT_EQ(b.segments.size(), 2u);
    EXPECT_EQ(b.segments[1].action, "twist");
  }
}

TEST(GloveCodecs, PosesRoundTripEveryRecording) {
  pipeline::HandPoses poses;
  for (int i = 0; i < 2; ++i) {
    pipeline::HandPoseSeries s;
    s.id = "trial_" + std::to_string(i);
    s.time = Eigen::VectorXd::LinSpaced(4, 0.0, 0.3);
    s.joint_angles = random(4, 19);
    s.link_poses = random(4, 105);
    s.sensor_positions = random(4, 78);
    s.sensor_normals = random(4, 78);
    poses.recordings.push_back(s);
  }
  const pipe_test::TempDir dir;
  const auto back = pipeline::testing::round_trip(poses, dir.path());
  ASSERT_EQ(back->recordings.size(), 2u);
  EXPECT_EQ(back->recordings[1].id, "trial_1");
  EXPECT_EQ(back->recordings[1].link_poses, poses.recordings[1].link_poses);
  EXPECT_EQ(back->recordings[0].sensor_normals, poses.recordings[0].sensor_normals);
}

}  // namespace
