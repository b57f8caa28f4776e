// The gripper reading's rate and delay (sensor.gripper_period, gripper_delay_*).
#include "gripper_reading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pipeline::baxter {
namespace {

// The times at which the reading changes when the fingers' reading steps from 12 to 98 at
// `step_at` (a command given then), sampled every 10 ms.
std::vector<double> change_times(GripperReading& reading, double step_at) {
  std::vector<double> changes;
  double last = 12;
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    if (std::abs(t - step_at) < 1e-9) reading.command();
    const double actual = t < step_at + 1e-9 ? 12.0 : std::round(12.0 + std::min(86.0, (t - step_at) * 200));
    const double r = reading.sample(t, actual);
    if (r != last) changes.push_back(t);
    last = r;
  }
  return changes;
}

TEST(GripperReading, ChangesOnlyAtItsRateAndAfterTheCommandsDelay) {
  SensorModel s;
  s.gripper_period = 0.11;
  s.gripper_delay_min = s.gripper_delay_max = 0.15;
  GripperReading nominal(s, nullptr);  // a status at the first sample (0.01 s), every 0.11 s after
  const auto changes = change_times(nominal, 1.0);
  ASSERT_GE(changes.size(), 4u);
  // The first status to see the fingers move is the first after 1.0 + 0.15 s: 0.01 + 11 x 0.11.
  EXPECT_NEAR(changes.front(), 0.01 + 11 * 0.11, 1e-6);
  for (size_t i = 1; i < changes.size(); ++i) EXPECT_NEAR(changes[i] - changes[i - 1], 0.11, 0.0101) << i;
}

TEST(GripperReading, WithoutRateOrDelayReadsTheFingers) {
  SensorModel s;
  GripperReading direct(s, nullptr);
  const auto changes = change_times(direct, 1.0);
  ASSERT_FALSE(changes.empty());
  EXPECT_NEAR(changes.front(), 1.01, 1e-6);  // 1.00 still reads 12 (the step's first sample)
  EXPECT_EQ(changes.size(), 43u);           // every sample while the reading climbs 86 units
}

TEST(GripperReading, DelayAndPhaseVaryWithinTheirRanges) {
  SensorModel s;
  s.gripper_period = 0.11;
  s.gripper_delay_min = 0.08;
  s.gripper_delay_max = 0.19;
  std::mt19937_64 rng(3);
  double lo = 1e9, hi = -1e9;
  for (int trial = 0; trial < 200; ++trial) {
    GripperReading reading(s, &rng);
    const auto changes = change_times(reading, 1.0);
    ASSERT_FALSE(changes.empty());
    lo = std::min(lo, changes.front() - 1.0);
    hi = std::max(hi, changes.front() - 1.0);
  }
  // First change: delay (0.08-0.19 s) + the wait for the next status (< 0.11 s), sampled at 10 ms.
  EXPECT_GE(lo, 0.08 - 1e-6);
  EXPECT_LE(hi, 0.01 + 0.19 + 0.11 + 0.01 + 1e-6);  // + the step before the fingers move, + one sample
  EXPECT_LT(lo, 0.11);  // both ends of the range occur
  EXPECT_GT(hi, 0.26);
}

}  // namespace
}  // namespace pipeline::baxter
