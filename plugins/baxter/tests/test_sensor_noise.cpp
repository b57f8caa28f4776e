// The wrist sensor's noise model on an arm away from the cap (no contact): white noise on a bias
// that stands while the arm is still and steps when the joints start to move (sensor.white_noise,
// bias, bias_start_correlation), with the values measured on the recordings (world_config).
#include "bottle_sim.h"
#include "world_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipeline::baxter {
namespace {

constexpr double kDt = 0.01;

// Still for 3 s, the wrist roll turned by `turn` rad over 1.5 s, still for 6 s.
JointTrajectory hold_turn_hold(const Joints& start, double turn) {
  const int hold = 300, move = 150, n = hold + move + 600;
  JointTrajectory t;
  t.time.resize(n);
  t.positions.resize(n, 7);
  t.gripper = Eigen::VectorXd::Constant(n, 0.085);  // open
  t.gripper_force = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    t.time[k] = kDt * k;
    const double s = std::clamp((k - hold) / static_cast<double>(move), 0.0, 1.0);
    Joints q = start;
    q[6] += turn * (1 - std::cos(M_PI * s)) / 2;
    t.positions.row(k) = q.transpose();
    t.labels.push_back(k < hold ? "before" : k < hold + move ? "turn" : "after");
  }
  return t;
}

// Samples [from, to) of one channel of a log.
std::vector<double> channel(const std::vector<SensorSample>& log, size_t from, size_t to, int c) {
  std::vector<double> x;
  for (size_t k = from; k < to; ++k) x.push_back(log[k].wrench[c]);
  return x;
}

double mean(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v / static_cast<double>(x.size());
  return m;
}

double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double v = 0;
  for (double e : x) v += (e - m) * (e - m) / static_cast<double>(x.size() - 1);
  return v;
}

// A twist's 3 rad of wrist roll and a tenth of it keep the same part of the bias: it steps when the
// joints start, not with their travel (which would keep 0.96 of it over the short turn).
class BaxterSensorNoise : public ::testing::TestWithParam<double> {};

TEST_P(BaxterSensorNoise, WhiteOnAStillArmOnABiasThatStepsWhenTheJointsStart) {
  const RobotPrimitives& robot = test_robot();
  BottleWorld world = test_world();
  world.failure.handover = false;  // no hand-over time before the arm's first motion
  const SensorModel& sensor = world.sensor;
  const Joints start(robot.arm.natural_pose);
  const double turn = GetParam();
  const auto trajectory = hold_turn_hold(start, turn);
  std::mt19937_64 rng(5);
  const int trials = 400;
  const size_t hold = 300, after = hold + 150;
  std::vector<std::vector<double>> before_means(6), after_means(6);
  std::vector<double> lag1(6, 0), lag100(6, 0);
  for (int trial = 0; trial < trials; ++trial) {
    SimulatedBottle sim(robot, world, "compatibility/5", start, &rng);
    sim.run(trajectory);
    const auto& log = sim.log();
    ASSERT_EQ(log.size(), after + 600);
    for (int c = 0; c < 6; ++c) {
      // The still end, once the motion's own disturbance has died away (5 correlation times).
      const size_t settled = after + static_cast<size_t>(5 * sensor.motion_noise_time / kDt);
      const auto b = channel(log, 0, hold, c), a = channel(log, settled, log.size(), c);
      before_means[c].push_back(mean(b));
      after_means[c].push_back(mean(a));
      std::vector<double> d1, d100;
      for (size_t k = 1; k < b.size(); ++k) d1.push_back(b[k] - b[k - 1]);
      for (size_t k = 100; k < b.size(); ++k) d100.push_back(b[k] - b[k - 100]);
      lag1[c] += variance(d1) / 2 / trials;
      lag100[c] += variance(d100) / 2 / trials;
    }
  }
  for (int c = 0; c < 6; ++c) {
    // Still: half the variance of differences is the white noise's, 10 ms or 1 s apart alike.
    EXPECT_NEAR(std::sqrt(lag1[c]), sensor.white_noise[c], 0.05 * sensor.white_noise[c]) << c;
    EXPECT_NEAR(std::sqrt(lag100[c]), sensor.white_noise[c], 0.05 * sensor.white_noise[c]) << c;
    // The still level spreads across trials by the bias, and the turn keeps bias_start_correlation of it.
    const double sb = std::sqrt(variance(before_means[c])), sa = std::sqrt(variance(after_means[c]));
    EXPECT_NEAR(sb, sensor.bias[c], 0.12 * sensor.bias[c]) << c;
    EXPECT_NEAR(sa, sensor.bias[c], 0.12 * sensor.bias[c]) << c;
    double cov = 0;
    const double mb = mean(before_means[c]), ma = mean(after_means[c]);
    for (int t = 0; t < trials; ++t) cov += (before_means[c][t] - mb) * (after_means[c][t] - ma) / (trials - 1);
    EXPECT_NEAR(cov / (sb * sa), sensor.bias_start_correlation, 0.1) << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Turns, BaxterSensorNoise, ::testing::Values(-3.0, -0.3));

}  // namespace
}  // namespace pipeline::baxter
