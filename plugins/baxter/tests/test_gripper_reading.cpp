// The gripper's timing (sensor.gripper_period, gripper_delay_*, gripper_status_lead): when the fingers
// start on a command and what the status reads.
#include "gripper_reading.h"
#include "world_config.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include "test_env.h"

#include <cmath>
#include <vector>

namespace pipeline::baxter {
namespace {

constexpr double kUnitsPerSecond = 195;  // the recordings' closing speed

struct Closure {
  std::vector<double> change_times, changed_values;
  double start = -1;  // s, when the fingers started
};

// A closure from 12 to 98 units commanded at `command_at`, sampled every 10 ms: the fingers move
// once the reading says they act on the command.
Closure close_once(GripperReading& reading, double command_at) {
  Closure c;
  double last = 12;
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    if (std::abs(t - command_at) < 1e-9) reading.command(t);
    if (c.start < 0 && t > command_at - 1e-9 && reading.acting(t)) c.start = t;
    const double actual = c.start < 0 ? 12.0 : std::round(12.0 + std::min(86.0, (t - c.start) * kUnitsPerSecond));
    const double r = reading.sample(t, actual);
    if (r != last) c.change_times.push_back(t), c.changed_values.push_back(r);
    last = r;
  }
  return c;
}

TEST(GripperReading, FingersStartJustBeforeAStatusAfterTheCommandsDelay) {
  SensorModel s;
  s.gripper_period = 0.11;
  s.gripper_delay_min = s.gripper_delay_max = 0.15;
  s.gripper_status_lead = 0.013;
  GripperReading nominal(s, nullptr);  // statuses at 0, 0.11, 0.22, ... s
  const Closure c = close_once(nominal, 1.0);
  ASSERT_GE(c.change_times.size(), 4u);
  // The first status at or after 1.0 + 0.15 s is 11 x 0.11 = 1.21 s; the fingers started 13 ms before.
  EXPECT_NEAR(c.change_times.front(), 1.21, 1e-6);
  EXPECT_NEAR(c.start, 1.20, 1e-6);  // the first 10 ms sample at or after 1.21 - 0.013 s
  for (size_t i = 1; i < c.change_times.size(); ++i) EXPECT_NEAR(c.change_times[i] - c.change_times[i - 1], 0.11, 0.0101) << i;
  // Each status reads the fingers at its own time, 0.11 s of motion (21 units) apart.
  for (size_t i = 1; i + 1 < c.changed_values.size(); ++i) EXPECT_NEAR(c.changed_values[i] - c.changed_values[i - 1], 21.45, 1.01) << i;
}

TEST(GripperReading, WithoutRateOrDelayReadsTheFingersAtOnce) {
  SensorModel s;
  GripperReading direct(s, nullptr);
  const Closure c = close_once(direct, 1.0);
  EXPECT_NEAR(c.start, 1.0, 1e-9);
  ASSERT_FALSE(c.change_times.empty());
  EXPECT_NEAR(c.change_times.front(), 1.01, 1e-6);
  EXPECT_EQ(c.change_times.size(), 44u);  // every sample while the reading climbs 86 units at 1.95 a sample
}

TEST(GripperReading, ALaterCommandReplacesOneTheFingersHaveNotStartedOn) {
  SensorModel s;
  s.gripper_period = 0.11;
  s.gripper_delay_min = s.gripper_delay_max = 0.15;
  s.gripper_status_lead = 0.013;
  GripperReading reading(s, nullptr);
  reading.command(1.0);
  EXPECT_FALSE(reading.acting(1.1));
  reading.command(1.1);  // before the first was sent: the driver sends only the latest
  EXPECT_FALSE(reading.acting(1.2));
  EXPECT_TRUE(reading.acting(1.32 - 0.013));  // the status at 12 x 0.11 s after 1.1 + 0.15
}

// As in the recordings (97 closures of both days): the first status that shows a closure comes
// 0.08-0.30 s after the command and reads 1-4 units from the start, where a status at an arbitrary
// phase of the motion would read 0-21.
TEST(GripperReading, FirstStatusComesAsInTheRecordingsAndReadsTheFingersJustStarted) {
  SensorModel s;
  s.gripper_period = 0.11;
  s.gripper_delay_min = 0.08;
  s.gripper_delay_max = 0.19;
  s.gripper_status_lead = 0.013;
  std::mt19937_64 rng(3);
  double lo = 1e9, hi = -1e9;
  for (int trial = 0; trial < 200; ++trial) {
    GripperReading reading(s, &rng);
    const Closure c = close_once(reading, 1.0);
    ASSERT_FALSE(c.change_times.empty());
    lo = std::min(lo, c.change_times.front() - 1.0);
    hi = std::max(hi, c.change_times.front() - 1.0);
    EXPECT_GE(c.changed_values.front() - 12, 1) << trial;
    EXPECT_LE(c.changed_values.front() - 12, 4) << trial;
  }
  // Delay (0.08-0.19 s) + the wait for the next status (< 0.11 s), logged at the next 10 ms sample.
  EXPECT_GE(lo, 0.08 - 1e-6);
  EXPECT_LE(hi, 0.19 + 0.11 + 0.01 + 1e-6);
  EXPECT_LT(lo, 0.11);  // both ends of the range occur
  EXPECT_GT(hi, 0.26);
}

// The lead is the world's, so a world file can change it, and one outside a status period is refused.
TEST(GripperReading, TheStatusLeadIsAWorldFieldAndStaysWithinAStatusPeriod) {
  BottleWorld w = default_world();
  EXPECT_DOUBLE_EQ(w.sensor.gripper_status_lead, 0.013);
  w.sensor.gripper_status_lead = 0.05;
  const pipe_test::TempDir dir;
  write_bottle_world(w, dir / "world.json");
  const auto back = read_bottle_world(dir / "world.json");
  EXPECT_DOUBLE_EQ(back->sensor.gripper_status_lead, 0.05);
  SensorModel s = back->sensor;
  s.gripper_delay_min = s.gripper_delay_max = 0.15;
  GripperReading early(s, nullptr);
  early.command(1.0);  // the status at 1.21 s
  EXPECT_FALSE(early.acting(1.21 - 0.051));
  EXPECT_TRUE(early.acting(1.21 - 0.049));
  w.sensor.gripper_status_lead = 0.2;
  try {
    validate_world(w);
    FAIL() << "a lead longer than the status period was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gripper_status_lead"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipeline::baxter
