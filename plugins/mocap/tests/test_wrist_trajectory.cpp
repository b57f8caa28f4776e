#include "stages/mocap_stages.h"
#include "wrist_trajectory.h"

#include <pipe/error.h>
#include <pipe/testing.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>

using pipeline::MocapRecording;
using pipeline::RigidBodyTrack;

namespace {

// A hand reaching from afar onto a lid on a bottle at the origin, pressing it 5 mm, twisting
// its wrist (pointing down) by 1 rad about the bottle's axis, and carrying the lid away.
MocapRecording reach_twist_and_carry() {
  const int frames = 400;
  MocapRecording r;
  r.id = "demo";
  r.time = Eigen::VectorXd::LinSpaced(frames, 0.0, 0.01 * (frames - 1));
  auto track = [&](const char* name) {
    RigidBodyTrack t{name, Eigen::MatrixX3d::Zero(frames, 3), Eigen::MatrixX4d::Zero(frames, 4),
                     std::vector<bool>(static_cast<size_t>(frames), true)};
    t.orientation.col(0).setOnes();
    return t;
  };
  RigidBodyTrack bottle = track("bottle"), lid = track("lid"), wrist = track("wrist");
  const Eigen::Quaterniond down(Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX()));
  for (int f = 0; f < frames; ++f) {
    const double s = f / 100.0;  // four phases of 100 frames
    Eigen::Vector3d w, l(0, 0, 0.1);
    double twist = 0;
    if (s < 1) {
      w = Eigen::Vector3d(0.3, 0, 0.3) * (1 - s) + Eigen::Vector3d(0, 0, 0.15) * s;
    } else if (s < 2) {
      w = Eigen::Vector3d(0, 0, 0.15 - 0.005 * (s - 1));
    } else if (s < 3) {
      w = Eigen::Vector3d(0, 0, 0.145);
      twist = s - 2;
    } else {
      w = Eigen::Vector3d(0, 0, 0.145 + 0.3 * (s - 3));
      l = w - Eigen::Vector3d(0, 0, 0.05);  // the lid in the hand, close to the wrist
      twist = 1;
    }
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ())) * down;
    wrist.position.row(f) = w.transpose();
    wrist.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
    lid.position.row(f) = l.transpose();
  }
  r.bodies = {wrist, bottle, lid};
  return r;
}

}  // namespace

TEST(MocapWristTrajectory, AnchorsOnTheClosedCapKeepsTheManipulationAndFollowsTheTwist) {
  pipeline::mocap::WristTrajectoryOptions o;
  o.radius = 0.05;
  const pipeline::Table t = pipeline::mocap::wrist_trajectory(reach_twist_and_carry(), o);
  const auto &z = t.numbers("z"), &x = t.numbers("x"), &yaw = t.numbers("yaw"), &time = t.numbers("time");
  // Zero is the lowest point on the closed lid (the press), not the end, where the wrist is
  // nearest the lid it carries away.
  EXPECT_NEAR(*std::min_element(z.begin(), z.end()), 0.0, 1e-12);
  for (size_t i = 0; i < t.rows(); ++i) {
    EXPECT_LE(std::hypot(x[i], z[i]), 0.05 + 1e-12);  // the far reach and the carrying are left out
  }
  EXPECT_GT(z.front(), 0.0);
  // 20 Hz resampling of 100 Hz frames.
  for (size_t i = 1; i < t.rows(); ++i) EXPECT_GE(time[i] - time[i - 1], 0.05 - 1e-9);
  // The twist of the down-pointing hand is read as a heading change of 1 rad.
  EXPECT_NEAR(yaw.back(), 1.0, 0.02);
  EXPECT_NEAR(yaw.front(), 0.0, 1e-9);
}

// The hand of reach_twist_and_carry closing halfway through the press and opening as it
// carries the lid away (mean index and middle flexion 0 or 2 rad).
pipeline::HandPoseSeries closing_hand(const MocapRecording& r) {
  pipeline::HandPoseSeries h;
  h.id = r.id;
  h.time = r.time;
  h.joint_angles = Eigen::MatrixXd::Zero(r.time.size(), pipeline::GloveLayout::kJoints);
  for (Eigen::Index f = 150; f < 300; ++f)
    for (int j : {4, 5, 6, 8, 9, 10}) h.joint_angles(f, j) = 2.0 / 3;
  return h;
}

TEST(MocapWristTrajectory, HandPosesGiveTheGripAndAnchorWhereTheHandCloses) {
  const MocapRecording r = reach_twist_and_carry();
  const pipeline::HandPoseSeries hand = closing_hand(r);
  pipeline::mocap::WristTrajectoryOptions o;
  o.radius = 0.05;
  const pipeline::Table t = pipeline::mocap::wrist_trajectory(r, o, &hand);
  ASSERT_TRUE(t.has("grip"));
  const auto &grip = t.numbers("grip"), &z = t.numbers("z");
  const auto first = std::find(grip.begin(), grip.end(), 1.0);
  ASSERT_NE(first, grip.end());
  const size_t closes = static_cast<size_t>(first - grip.begin());
  // The robot's fingers must take hold where the hand's did: there the trajectory is zero, and the
  // rest of the press (to 5 mm below the hand's start) goes on below it.
  EXPECT_NEAR(z[closes], 0.0, 3e-4);  // within one 20 Hz sample of the press
  EXPECT_NEAR(*std::min_element(z.begin(), z.end()), -0.0025, 2e-4) << "z at the close " << z[closes];
  // Closed for the 1.5 s from frame 150 to 300 in one stretch, open before and after.
  const size_t closed = static_cast<size_t>(std::count(grip.begin(), grip.end(), 1.0));
  EXPECT_TRUE(std::all_of(first, first + static_cast<std::ptrdiff_t>(closed), [](double g) { return g == 1.0; }));
  EXPECT_GT(closes, 0u);
  EXPECT_LT(closes + closed, t.rows());
  EXPECT_NEAR(static_cast<double>(closed), 30.0, 1.0);  // 1.5 s at 20 Hz
  EXPECT_FALSE(pipeline::mocap::wrist_trajectory(r, o).has("grip")) << "no hand poses, no grip column";
}

TEST(MocapWristTrajectory, StageNamesDemonstrationsWithoutHandPoses) {
  auto demos = std::make_shared<pipeline::Demonstrations>();
  pipeline::Demonstration d;
  d.id = "demo";
  d.mocap = reach_twist_and_carry();
  demos->demos.push_back(d);
  auto hands = std::make_shared<pipeline::HandPoses>();
  hands->recordings.push_back(closing_hand(d.mocap));
  pipeline::mocap::WristTrajectory stage;
  const auto t = pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}, {"hands", {hands}}})
                     .get<pipeline::Table>("trajectory");
  EXPECT_TRUE(t->has("grip"));
  hands->recordings.front().id = "another";
  try {
    pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}, {"hands", {hands}}});
    FAIL() << "hand poses of another demonstration were accepted";
  } catch (const pipeline::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no hand poses of demonstration 'demo'"), std::string::npos) << e.what();
  }
}

TEST(MocapWristTrajectory, RefusesARecordingWithoutTheLid) {
  MocapRecording r = reach_twist_and_carry();
  r.bodies.pop_back();
  EXPECT_THROW(pipeline::mocap::wrist_trajectory(r, {}), pipeline::Error);
}

TEST(MocapWristTrajectory, StageNamesAnUnknownDemonstration) {
  auto demos = std::make_shared<pipeline::Demonstrations>();
  pipeline::Demonstration d;
  d.id = "trial_a";
  d.mocap = reach_twist_and_carry();
  demos->demos.push_back(d);
  pipeline::mocap::WristTrajectory stage;
  const auto ok = pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}}).get<pipeline::Table>("trajectory");
  EXPECT_GT(ok->rows(), 10u);
  try {
    pipeline::testing::run_stage(stage, {{"demonstrations", {demos}}}, {{"demonstration", "trial_b"}});
    FAIL() << "an unknown demonstration was accepted";
  } catch (const pipeline::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no demonstration 'trial_b'"), std::string::npos) << e.what();
  }
}
