// Clock synchronisation from the data: streams of one simulated hand with a known clock offset.
#include "clock_sync.h"
#include "error_of.h"
#include "stages/mocap_stages.h"

#include <pipe/testing.h>

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

using namespace pipeline::mocap;
using mocap_test::error_of;
using pipeline::GloveLayout;
using pipeline::GloveRecording;
using pipeline::GloveStreams;
using pipeline::MocapRecording;
using pipeline::MocapRecordings;
using pipeline::RigidBodyTrack;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// The hand's orientation on the true clock, integrated at 1 kHz from an angular velocity:
// `periodic` turns it back and forth about one axis every 1.6 s (a steady rhythm); otherwise
// it makes irregular turns (Gaussian pulses of random axis, size and time).
struct Hand {
  double dt = 1e-3;
  std::vector<Eigen::Quaterniond> q;
  Eigen::Quaterniond at(double t) const {
    const double s = std::clamp(t / dt, 0.0, static_cast<double>(q.size() - 1));
    const auto i = static_cast<size_t>(std::floor(s));
    return i + 1 < q.size() ? q[i].slerp(s - static_cast<double>(i), q[i + 1]) : q.back();
  }
};

Hand make_hand(double duration, unsigned seed, bool periodic, bool still = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  struct Pulse {
    double t, width;
    Eigen::Vector3d w;
  };
  std::vector<Pulse> pulses;
  for (double t = 0.3; t < duration; t += 0.4 + 0.8 * u(rng))
    pulses.push_back({t, 0.08 + 0.15 * u(rng), Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized() * (1 + 3 * u(rng))});
  Hand h;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (double t = 0; t <= duration; t += h.dt) {
    h.q.push_back(q);
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (periodic) w = Eigen::Vector3d::UnitZ() * 2.0 * std::sin(2 * kPi * t / 1.6);
    else
      for (const Pulse& p : pulses) w += p.w * std::exp(-0.5 * std::pow((t - p.t) / p.width, 2));
    if (still) w.setZero();
    if (w.norm() > 0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * h.dt, w.normalized()))).normalized();
  }
  return h;
}

Eigen::Quaterniond noise(std::mt19937& rng, double sd) {
  std::normal_distribution<double> n(0, sd);
  const Eigen::Vector3d r(n(rng), n(rng), n(rng));
  return r.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(r.norm(), r.normalized())) : Eigen::Quaterniond::Identity();
}

// The glove at 40 Hz on the true clock (0.2 degrees of noise, 0.05 deg/s of yaw drift, the
// simulator's figures), in its own world frame and through a mount rotation.
GloveRecording glove_of(const Hand& h, double duration, unsigned seed) {
  std::mt19937 rng(seed);
  GloveRecording g;
  g.id = "trial";
  const auto n = static_cast<Eigen::Index>(duration * 40);
  g.time = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) / 40);
  g.quaternions = Eigen::MatrixXd::Zero(n, 4 * GloveLayout::kImus);
  g.voltages = Eigen::MatrixXd::Zero(n, GloveLayout::kForceSensors);
  const Eigen::Quaterniond world(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::Quaterniond drift(Eigen::AngleAxisd(0.05 * kDeg * g.time(f), Eigen::Vector3d::UnitZ()));
    const Eigen::Quaterniond q = (drift * world * h.at(g.time(f)) * mount * noise(rng, 0.2 * kDeg)).normalized();
    for (int i = 0; i < GloveLayout::kImus; ++i) g.quaternions.block<1, 4>(f, 4 * i) << q.w(), q.x(), q.y(), q.z();
  }
  return g;
}

// Vicon at 100 Hz whose clock reads true time - offset, frame 1 at true time `start`, with a
// 0.3 s occlusion of the wrist.
MocapRecording vicon_of(const Hand& h, double start, double duration, double offset, unsigned seed) {
  std::mt19937 rng(seed);
  MocapRecording m;
  m.id = "trial";
  const auto n = static_cast<Eigen::Index>(duration * 100);
  m.time.resize(n);
  RigidBodyTrack wrist{"wrist", Eigen::MatrixX3d::Zero(n, 3), Eigen::MatrixX4d::Zero(n, 4), std::vector<bool>(static_cast<size_t>(n), true)};
  for (Eigen::Index f = 0; f < n; ++f) {
    const double t = start + static_cast<double>(f) / 100;
    m.time(f) = t - offset;
    const Eigen::Quaterniond q = (h.at(t) * noise(rng, 0.1 * kDeg)).normalized();
    wrist.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
    if (f >= 300 && f < 330) wrist.valid[static_cast<size_t>(f)] = false;
  }
  m.bodies = {wrist};
  return m;
}

}  // namespace

TEST(MocapClockSync, RecoversAKnownOffsetWithinAViconFrame) {
  const Hand hand = make_hand(16, 3, false);
  const GloveRecording glove = glove_of(hand, 15, 4);
  // Positive and negative offsets, neither a multiple of the lag grid or of either frame period.
  for (const double offset : {0.737, -1.2345, 0.12}) {
    const MocapRecording vicon = vicon_of(hand, 0.5, 14, offset, 5);
    const ClockOffset c = estimate_clock_offset(glove, vicon, {});
    EXPECT_NEAR(c.offset, offset, 0.01) << "offset " << offset;
    EXPECT_GT(c.correlation, 0.9);
    EXPECT_GT(c.residual_ratio, 2.0);
    EXPECT_GT(c.samples, 1000u);
  }
}

TEST(MocapClockSync, SynchroniseShiftsEachPartnerOntoTheGloveClock) {
  const Hand hand = make_hand(16, 8, false);
  GloveStreams glove;
  glove.recordings = {glove_of(hand, 15, 1)};
  MocapRecordings vicon;
  vicon.recordings = {vicon_of(hand, 1.0, 13, 2.5, 2)};
  const double before = vicon.recordings[0].time(0);
  const std::vector<ClockOffset> found = synchronise(glove, vicon, {});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, "trial");
  EXPECT_NEAR(vicon.recordings[0].time(0), before + found[0].offset, 1e-12);
  EXPECT_NEAR(vicon.recordings[0].time(0), 1.0, 0.01);  // frame 1 was taken at true (glove) time 1 s
}

TEST(MocapClockSync, FailsWhenTheStreamsCannotBeMatched) {
  const Hand hand = make_hand(16, 3, false);
  const GloveRecording glove = glove_of(hand, 15, 4);
  // Too far apart for max_lag: no offset within it makes the streams overlap.
  const std::string apart = error_of([&] { estimate_clock_offset(glove, vicon_of(hand, 0.5, 14, -40, 5), {}); });
  EXPECT_NE(apart.find("recording 'trial'"), std::string::npos) << apart;
  EXPECT_NE(apart.find("do not overlap"), std::string::npos) << apart;
  // A hand at rest: only noise to correlate.
  const Hand still = make_hand(16, 3, false, true);
  const std::string flat = error_of([&] { estimate_clock_offset(glove_of(still, 15, 4), vicon_of(still, 0.5, 14, 0.3, 5), {}); });
  EXPECT_NE(flat.find("below min_correlation"), std::string::npos) << flat;
  // A steady rhythm: every period fits as well as the true offset.
  const Hand rhythm = make_hand(16, 3, true);
  const std::string periodic = error_of([&] { estimate_clock_offset(glove_of(rhythm, 15, 4), vicon_of(rhythm, 0.5, 14, 0.3, 5), {}); });
  EXPECT_NE(periodic.find("ambiguous clock offset"), std::string::npos) << periodic;
  // The body fixed to the hand must be in the recording.
  ClockSyncOptions other;
  other.body = "hand";
  const std::string missing = error_of([&] { estimate_clock_offset(glove, vicon_of(hand, 0.5, 14, 0.3, 5), other); });
  EXPECT_NE(missing.find("hand"), std::string::npos) << missing;
  ClockSyncOptions bad;
  bad.step = 0;
  EXPECT_NE(error_of([&] { estimate_clock_offset(glove, vicon_of(hand, 0.5, 14, 0.3, 5), bad); }).find("step"), std::string::npos);
}

TEST(MocapClockSync, AlignStageSynchronisesAndReportsTheOffsets) {
  const Hand hand = make_hand(16, 8, false);
  auto glove = std::make_shared<GloveStreams>();
  glove->recordings = {glove_of(hand, 15, 1)};
  auto vicon = std::make_shared<MocapRecordings>();
  vicon->recordings = {vicon_of(hand, 1.0, 13, 0.815, 2)};
  const pipeline::testing::Inputs inputs = {{"glove", {glove}}, {"mocap", {vicon}}};
  Align stage;
  const auto synced = pipeline::testing::run_stage(stage, inputs);
  const auto table = synced.get<pipeline::Table>("offsets");
  ASSERT_EQ(table->rows(), 1u);
  EXPECT_EQ(table->strings("id")[0], "trial");
  EXPECT_NEAR(table->numbers("offset")[0], 0.815, 0.01);
  EXPECT_GT(table->numbers("residual_ratio")[0], 2.0);
  // Cut to the overlap on the glove's clock: the Vicon ran from true time 1 s to 14 s.
  const pipeline::Demonstration& d = synced.get<pipeline::Demonstrations>("demonstrations")->demos.at(0);
  EXPECT_NEAR(d.glove.time(0), 1.0, 0.026);
  // sync: none takes the clocks as they are: the overlap is where the Vicon clock says.
  const auto as_recorded = pipeline::testing::run_stage(stage, inputs, {{"sync", "none"}});
  EXPECT_EQ(as_recorded.get<pipeline::Table>("offsets")->numbers("offset")[0], 0.0);
  EXPECT_NEAR(as_recorded.get<pipeline::Demonstrations>("demonstrations")->demos.at(0).glove.time(0), 1.0 - 0.815, 0.026);
  // A search too narrow for the offset: the errors name the recording and the parameter to change.
  const std::string narrow = error_of([&] { pipeline::testing::run_stage(stage, inputs, {{"max_lag", 0.5}}); });
  EXPECT_NE(narrow.find("recording 'trial'"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("below min_correlation 0.5: within +-0.5 s (max_lag)"), std::string::npos) << narrow;
  const std::string edge = error_of([&] { pipeline::testing::run_stage(stage, inputs, {{"max_lag", 0.78}}); });
  EXPECT_NE(edge.find("is at the edge of the search (+-0.78 s): the offset may be larger, raise max_lag"), std::string::npos) << edge;
}
