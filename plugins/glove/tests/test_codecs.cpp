// The glove's value types survive the trip through their codecs (the cache and run outputs),
// every recording and every array.
#include <pipe/testing.h>
#include <pipe/error.h>
#include <pipe/vocab/forces.h>
#include <pipe/vocab/glove.h>

#include <gtest/gtest.h>
#include <test_env.h>

#include <cmath>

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

TEST(GloveCodecs, StreamsKeepTheirForceUnitAndOlderOnesReadAsVolts) {
  pipeline::GloveStreams streams;
  for (const auto unit : {pipeline::ForceUnit::firmware, pipeline::ForceUnit::volts}) {
    pipeline::GloveRecording r;
    r.id = pipeline::to_string(unit);
    r.time = Eigen::VectorXd::LinSpaced(3, 0.0, 1.0);
    r.quaternions = random(3, 60);
    r.voltages = random(3, 26);
    r.force_unit = unit;
    streams.recordings.push_back(r);
  }
  const pipe_test::TempDir dir;
  const auto back = pipeline::testing::round_trip(streams, dir / "now");
  EXPECT_EQ(back->recordings.at(0).force_unit, pipeline::ForceUnit::firmware);
  EXPECT_EQ(back->recordings.at(1).force_unit, pipeline::ForceUnit::volts);

  // An entry saved before recordings carried a unit (no "force_unit") holds volts; a unit that is
  // neither is an error naming the recording.
  nlohmann::json entry = pipeline::vocab_io::write_glove_recording(dir.path(), "old", streams.recordings[0]);
  EXPECT_EQ(entry.at("force_unit"), "firmware");
  entry.erase("force_unit");
  EXPECT_EQ(pipeline::vocab_io::read_glove_recording(dir.path(), entry).force_unit, pipeline::ForceUnit::volts);
  entry["force_unit"] = "kg";
  try {
    pipeline::vocab_io::read_glove_recording(dir.path(), entry);
    ADD_FAILURE() << "a unit 'kg' was accepted";
  } catch (const pipeline::Error& e) {
    EXPECT_NE(std::string(e.what()).find("recording 'firmware': force unit 'kg' is neither"), std::string::npos) << e.what();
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

TEST(GloveCodecs, VertexForcesKeepTheirVectorsAndStayReadableWithout) {
  pipeline::VertexForces forces;
  forces.mesh_name = "bottle1_lid";
  forces.vertices = random(4, 3);
  forces.normals = Eigen::MatrixX3d::Zero(4, 3);
  forces.normals.col(2).setOnes();  // all facing up, as on a lid's top
  pipeline::VertexForceSeries s;
  s.demo_id = "trial_0";
  s.time = Eigen::VectorXd::LinSpaced(3, 0.0, 0.1);
  s.magnitude = random(3, 4).cwiseAbs();
  s.contact_total = s.magnitude.rowwise().sum();
  s.force = random(3, 12);
  forces.demos.push_back(s);
  const pipe_test::TempDir dir;
  const auto back = pipeline::testing::round_trip(forces, dir / "with");
  ASSERT_EQ(back->demos.size(), 1u);
  EXPECT_EQ(back->normals, forces.normals);
  EXPECT_EQ(back->demos[0].force, s.force);
  EXPECT_EQ(back->demos[0].magnitude, s.magnitude);
  // With the normals up, pressing is the downward component and the rest lies in x and y.
  const Eigen::MatrixXd pressing = back->normal_part(0), along = back->tangential_part(0);
  EXPECT_DOUBLE_EQ(pressing(1, 2), -s.force(1, 8));
  EXPECT_DOUBLE_EQ(along(2, 3), std::hypot(s.force(2, 9), s.force(2, 10)));

  // Magnitudes alone (an older cache, another producer) still read; the split then says why not.
  pipeline::VertexForces plain = forces;
  plain.normals.resize(0, 3);
  plain.demos[0].force.resize(0, 0);
  const auto old = pipeline::testing::round_trip(plain, dir / "without");
  EXPECT_EQ(old->demos[0].force.size(), 0);
  EXPECT_EQ(old->demos[0].magnitude, s.magnitude);
  EXPECT_THROW(old->normal_part(0), pipeline::Error);
}

}  // namespace
