#include "align.h"
#include "stages/mocap_stages.h"
#include "tracks.h"

#include <pipe/testing.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

using namespace pipeline::mocap;
using pipeline::MocapRecording;
using pipeline::RigidBodyTrack;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A lid turning about z at `rate` rad/s and rising at `lift` m/s above a bottle at the origin.
MocapRecording turning_lid(int frames, double dt, double rate, double lift) {
  MocapRecording r;
  r.id = "demo";
  r.time = Eigen::VectorXd::LinSpaced(frames, 0.0, dt * (frames - 1));
  RigidBodyTrack bottle{"bottle", Eigen::MatrixX3d::Zero(frames, 3), Eigen::MatrixX4d::Zero(frames, 4),
                        std::vector<bool>(static_cast<size_t>(frames), true)};
  bottle.orientation.col(0).setOnes();
  RigidBodyTrack lid = bottle;
  lid.name = "lid";
  for (int f = 0; f < frames; ++f) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rate * r.time(f), Eigen::Vector3d::UnitZ()));
    lid.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
    lid.position.row(f) << 0, 0, 0.1 + lift * r.time(f);
  }
  r.bodies = {bottle, lid};
  return r;
}

}  // namespace

TEST(MocapTracks, UnwrapsAcrossFullTurns) {
  Eigen::VectorXd wrapped(40), truth(40);
  for (int i = 0; i < 40; ++i) {
    truth(i) = 0.5 * i;  // 19.5 rad: more than three turns
    wrapped(i) = std::atan2(std::sin(truth(i)), std::cos(truth(i)));
  }
  EXPECT_LT((unwrap(wrapped) - truth).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((unwrap(-wrapped) + truth).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(MocapTracks, LidAngleFollowsTwoTurnsAndTheDistanceTheLift) {
  const MocapRecording r = turning_lid(201, 0.01, 2 * kPi, 0.05);  // two turns in 2 s
  const LidState s = lid_state(r, "bottle", "lid");
  EXPECT_NEAR(s.angle(200), 4 * kPi, 1e-9);
  EXPECT_NEAR(s.angle(50), kPi, 1e-9);
  EXPECT_NEAR(s.distance(0), 0.1, 1e-12);
  EXPECT_NEAR(s.distance(200), 0.2, 1e-12);
  EXPECT_EQ(s.invalid, 0u);
}

TEST(MocapTracks, FillsShortGapsBySlerpAndLeavesLongOnes) {
  MocapRecording r = turning_lid(101, 0.01, kPi / 2, 0.1);
  RigidBodyTrack lid = r.bodies[1];
  const RigidBodyTrack truth = lid;
  for (int f = 10; f < 15; ++f) lid.valid[static_cast<size_t>(f)] = false;  // 50 ms
  for (int f = 40; f < 80; ++f) lid.valid[static_cast<size_t>(f)] = false;  // 400 ms
  lid.valid[0] = false;                                                      // at the start
  const size_t filled = fill_gaps(lid, r.time, 0.1);
  EXPECT_EQ(filled, 5u);
  for (int f = 10; f < 15; ++f) {
    EXPECT_TRUE(lid.valid[static_cast<size_t>(f)]);
    EXPECT_LT((lid.orientation.row(f) - truth.orientation.row(f)).norm(), 1e-9);  // constant rate: slerp is exact
    EXPECT_LT((lid.position.row(f) - truth.position.row(f)).norm(), 1e-12);
  }
  for (int f = 40; f < 80; ++f) EXPECT_FALSE(lid.valid[static_cast<size_t>(f)]);
  EXPECT_FALSE(lid.valid[0]);
}

TEST(MocapTracks, AlignsOnTheGloveClock) {
  pipeline::GloveRecording glove;
  glove.id = "demo";
  glove.time = Eigen::VectorXd::LinSpaced(41, -0.2, 0.8);  // 40 Hz, starts before the mocap
  glove.quaternions = Eigen::MatrixXd::Zero(41, 60);
  glove.voltages = Eigen::MatrixXd::Zero(41, 26);
  glove.segments = {{"approach", -0.2, 0.3}, {"twist", 0.3, 0.8}};
  glove.info = {{"bottle", "bottle1"}, {"strategy", "push_twist"}};
  glove.force_unit = pipeline::ForceUnit::firmware;  // the glove driver's forces, already through the law
  const MocapRecording m = turning_lid(101, 0.01, 1.0, 0.0);  // 0 .. 1 s at 100 Hz
  const pipeline::Demonstration d = align_recording(glove, m);
  EXPECT_EQ(d.glove.force_unit, pipeline::ForceUnit::firmware) << "the cut keeps the stream's unit";
  EXPECT_NEAR(d.glove.time(0), 0.0, 1e-12);
  EXPECT_EQ(d.glove.time.size(), 33);
  EXPECT_EQ(d.mocap.time, d.glove.time);
  EXPECT_EQ(d.bottle, "bottle1");
  EXPECT_NEAR(d.segments.front().t_begin, 0.0, 1e-12);
  // The lid's angle at t = 0.4125 is 0.4125 rad (slerp between 0.41 and 0.42).
  const Eigen::Index f = 16;
  const Eigen::Quaterniond q(d.mocap.bodies[1].orientation(f, 0), 0, 0, d.mocap.bodies[1].orientation(f, 3));
  EXPECT_NEAR(2 * std::atan2(q.z(), q.w()), d.glove.time(f), 1e-9);
  pipeline::MocapRecordings none;
  pipeline::GloveStreams gs;
  gs.recordings = {glove};
  EXPECT_THROW(align_all(gs, none), pipeline::Error);
}

TEST(MocapTracks, ObjectStatePerActionSegmentNormalised) {
  auto demos = std::make_shared<pipeline::Demonstrations>();
  pipeline::Demonstration d;
  d.id = "demo";
  d.mocap = turning_lid(100, 0.01, 2 * kPi, 0.0);  // one turn per second
  d.glove.time = d.mocap.time;
  d.segments = {{"push", 0.0, 0.5}, {"twist", 0.5, 1.0}};
  demos->demos.push_back(d);
  ObjectState stage;
  const auto result = pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}}, {{"segments", "action"}});
  const auto states = result.get<pipeline::ObjectStates>("states");
  ASSERT_EQ(states->demos.size(), 1u);
  const auto& s = states->demos[0];
  ASSERT_EQ(s.angle.size(), 2);
  EXPECT_TRUE(states->per_segment && states->normalised);
  EXPECT_DOUBLE_EQ(s.angle(0), 0.0);
  EXPECT_DOUBLE_EQ(s.angle(1), 1.0);
  // Means over frames 0..49 and 50..99 of 2 pi t: 0.245 pi and 0.745 pi rad.
  EXPECT_NEAR(states->angle_min, 2 * kPi * 0.245, 1e-9);
  EXPECT_NEAR(states->angle_max, 2 * kPi * 0.745, 1e-9);
  EXPECT_EQ(s.first_frame(1), 50);
  EXPECT_EQ(s.last_frame(1), 99);
  EXPECT_EQ(s.force_type(1), 7);  // twist in the 13-entry index
  const auto frames = pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}},
                                                    {{"segments", "frame"}, {"normalise", false}});
  EXPECT_NEAR(frames.get<pipeline::ObjectStates>("states")->demos[0].angle(99), 2 * kPi * 0.99, 1e-9);
}

TEST(MocapTracks, SegmentStatesAverageOverForceSegments) {
  auto frames = std::make_shared<pipeline::ObjectStates>();
  pipeline::ObjectStateSeries f;
  f.demo_id = "demo";
  f.time = Eigen::VectorXd::LinSpaced(10, 0.0, 0.9);
  f.distance = Eigen::VectorXd::Constant(10, 0.1);
  f.angle = Eigen::VectorXd::LinSpaced(10, 0.0, 9.0);
  frames->demos.push_back(f);
  auto types = std::make_shared<pipeline::ForceTypes>();
  types->demo_ids = {"demo"};
  types->segments = {{0, 0, 3, 2, 0.0, 0.3}, {0, 4, 9, 5, 0.4, 0.9}};
  SegmentStates stage;
  const auto r = pipeline::testing::run_stage(stage, {{"states", {frames}}, {"force_types", {types}}});
  const auto s = r.get<pipeline::ObjectStates>("segment_states");
  ASSERT_EQ(s->demos[0].angle.size(), 2);
  EXPECT_NEAR(s->angle_min, 1.5, 1e-12);  // mean of 0..3
  EXPECT_NEAR(s->angle_max, 6.5, 1e-12);  // mean of 4..9
  EXPECT_EQ(s->demos[0].force_type(1), 5);
  EXPECT_NEAR(s->demos[0].time(1), 0.65, 1e-12);
  EXPECT_DOUBLE_EQ(s->demos[0].distance(0), 0.0);  // constant distance maps to 0
}
