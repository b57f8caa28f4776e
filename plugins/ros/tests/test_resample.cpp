// Resampling unsynchronised streams onto one clock: exact on signals the interpolation can
// represent, the nearest sample when asked, gaps dropped, the skew the frames carry, bad input.
#include "resample.h"

#include "error_of.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace pipeline::rosbridge {
namespace {

using ::testing::HasSubstr;

// A force-like stream, linear in time per column: lerp reproduces it exactly.
SampleStream linear_stream(const std::vector<double>& t) {
  SampleStream s{"/force", t, Eigen::MatrixXd(static_cast<Eigen::Index>(t.size()), 2), false};
  for (size_t k = 0; k < t.size(); ++k) s.values.row(static_cast<Eigen::Index>(k)) << 3 + 2 * t[k], -t[k];
  return s;
}

Eigen::Quaterniond rotation_at(double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(1.3 * t, Eigen::Vector3d(1, 2, 2) / 3)); }

// An orientation stream turning at a constant rate about one axis: slerp reproduces it exactly.
SampleStream rotating_stream(const std::vector<double>& t) {
  SampleStream s{"/imu", t, Eigen::MatrixXd(static_cast<Eigen::Index>(t.size()), 4), true};
  for (size_t k = 0; k < t.size(); ++k) {
    const Eigen::Quaterniond q = rotation_at(t[k]);
    s.values.row(static_cast<Eigen::Index>(k)) << q.w(), q.x(), q.y(), q.z();
  }
  return s;
}

std::vector<double> jittered(double start, double period, int n, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, jitter);
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(start + period * k + u(rng));
  return t;
}

TEST(Resample, LinearAndSlerpAreExactOnSignalsTheyRepresent) {
  // Forces at ~70 Hz, orientations at 50 Hz with receive jitter, starting 7 ms apart.
  const std::vector<double> tf = jittered(0.0, 1.0 / 70, 300, 0.004, 1), ti = jittered(0.007, 0.02, 200, 0.003, 2);
  const Resampled r = resample({linear_stream(tf), rotating_stream(ti)}, {50, Interpolation::linear, 0.1}, "test");
  const double start = std::max(tf.front(), ti.front()), end = std::min(tf.back(), ti.back());
  ASSERT_EQ(r.report.ticks, static_cast<size_t>(std::floor((end - start) * 50)) + 1);
  EXPECT_EQ(r.report.dropped, 0u);
  ASSERT_EQ(r.time.size(), static_cast<Eigen::Index>(r.report.ticks));
  EXPECT_DOUBLE_EQ(r.time(0), start);
  for (Eigen::Index k = 0; k < r.time.size(); ++k) {
    const double t = r.time(k);
    EXPECT_NEAR(t, start + 0.02 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(r.values[0](k, 0), 3 + 2 * t, 1e-12);
    EXPECT_NEAR(r.values[0](k, 1), -t, 1e-12);
    const Eigen::Quaterniond q = rotation_at(t);
    EXPECT_LT((r.values[1].row(k) - Eigen::RowVector4d(q.w(), q.x(), q.y(), q.z())).norm(), 1e-12) << "tick " << k;
  }
  EXPECT_NEAR(r.report.input_rate[0], 299 / (tf.back() - tf.front()), 1e-9);
  EXPECT_NEAR(r.report.input_rate[1], 199 / (ti.back() - ti.front()), 1e-9);
}

TEST(Resample, OrientationsKeepTheSignOfTheNearerSample) {
  // Consecutive samples in opposite hemispheres (q and -q are one rotation, and IMUs switch): a
  // tick just before the second sample reads it with its own sign, not its negation.
  SampleStream s = rotating_stream({0.0, 0.02, 0.04});
  s.values.row(1) *= -1;
  const Resampled r = resample({s}, {50, Interpolation::linear, 0.1}, "test");
  const Resampled just_before = resample({s}, {1 / (0.02 - 1e-9), Interpolation::linear, 0.1}, "test");
  ASSERT_GE(just_before.time.size(), 2);
  EXPECT_LT((just_before.values[0].row(1) - s.values.row(1)).norm(), 1e-6);
  EXPECT_EQ(r.values[0].row(1), s.values.row(1));  // on the sample itself
}

TEST(Resample, SkewIsTheSpreadOfTheNearestSamples) {
  // Stream a every 10 ms from 0, stream b every 30 ms from 4 ms; ticks every 10 ms from 4 ms.
  std::vector<double> ta, tb;
  for (int k = 0; k <= 30; ++k) ta.push_back(0.01 * k);
  for (int k = 0; k <= 9; ++k) tb.push_back(0.004 + 0.03 * k);
  const Resampled r = resample({linear_stream(ta), linear_stream(tb)}, {100, Interpolation::nearest, 1}, "test");
  double sum = 0, max = 0;
  for (Eigen::Index k = 0; k < r.time.size(); ++k) {
    const double t = r.time(k);
    const double na = ta[static_cast<size_t>(std::lround(t / 0.01))];
    const double nb = tb[static_cast<size_t>(std::lround((t - 0.004) / 0.03))];
    sum += std::abs(na - nb);
    max = std::max(max, std::abs(na - nb));
    // nearest: the sample's own values, not a blend
    EXPECT_NEAR(r.values[1](k, 0), 3 + 2 * nb, 1e-12) << "tick " << k;
  }
  EXPECT_NEAR(r.report.skew_mean, sum / static_cast<double>(r.time.size()), 1e-12);
  EXPECT_NEAR(r.report.skew_max, max, 1e-12);
  EXPECT_NEAR(r.report.skew_max, 0.014, 1e-12);  // e.g. the tick at 24 ms: a's sample at 20 ms, b's at 34 ms
}

TEST(Resample, TicksInsideALongGapAreDropped) {
  std::vector<double> t;
  for (int k = 0; k <= 10; ++k) t.push_back(0.02 * k);
  for (int k = 0; k <= 10; ++k) t.push_back(0.5 + 0.02 * k);  // 0.2 .. 0.5 s: 300 ms without a message
  const Resampled r = resample({linear_stream(t)}, {50, Interpolation::linear, 0.1}, "test");
  EXPECT_EQ(r.report.ticks, 36u);
  EXPECT_EQ(r.report.dropped, 14u);  // ticks at 0.22 .. 0.48 s
  for (Eigen::Index k = 0; k < r.time.size(); ++k) EXPECT_FALSE(r.time(k) > 0.2 + 1e-9 && r.time(k) < 0.5 - 1e-9);
}

TEST(Resample, BadStreamsAreNamed) {
  const std::vector<double> early{0, 0.1, 0.2}, late{1, 1.1};
  EXPECT_THAT(error_of([&] { resample({linear_stream(early), rotating_stream(late)}, {}, "x.bag"); }),
              HasSubstr("x.bag: the streams do not overlap in time: '/force' 0.000..0.200 s, '/imu' 1.000..1.100 s"));
  EXPECT_THAT(error_of([&] { resample({linear_stream({0, 0.1, 0.1})}, {}, "x.bag"); }),
              HasSubstr("x.bag: topic '/force': messages 1 and 2 both at 0.100000000 s"));
  EXPECT_THAT(error_of([&] { resample({linear_stream({}), rotating_stream(late)}, {}, "x.bag"); }),
              HasSubstr("topic '/force' has no messages"));
  EXPECT_THAT(error_of([&] {
                resample({linear_stream({0, 1}), rotating_stream({0.01, 0.98})}, {50, Interpolation::linear, 0.1}, "x.bag");
              }),
              HasSubstr("falls into a gap"));
}

}  // namespace
}  // namespace pipeline::rosbridge
