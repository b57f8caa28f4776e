// The simulated wrist sensor and gripper reading against the real Baxter recordings.
#include "action_runner.h"
#include "bottle_sim.h"
#include "recordings.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>

namespace pipeline::baxter {
namespace {

const char* kChannels[7] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"};

TEST(BaxterSensor, PerActionStatisticsMatchTheRecordings) {
  const RobotPrimitives& robot = test_robot();
  const std::vector<std::pair<std::string, std::string>> bottles{
      {"bottle64", "compatibility/1"}, {"bottle68", "compatibility/2"}, {"bottle69", "compatibility/5"}};
  int compared = 0;
  for (const auto& [recording, bottle] : bottles) {
    std::vector<std::vector<SensorSample>> real, simulated;
    std::mt19937_64 rng(17);
    // The recordings' pinch twists hold Tz near the thread torque, so their fingers did not slip
    // round at the full squeeze looking for the tabs: the bottle was presented with its tabs to
    // the fingers (our reading), as a zero tab-angle range gives.
    BottleWorld world = test_world();
    world.physics.tab_angle_range = 0;
    // Every recorded execution got its bottle (the gripper closed on a cap in all of them).
    world.failure.handover = false;
    for (int trial = 1; trial <= 10; ++trial) {  // all ten executions of each bottle
      auto log = read_recording(pipe_test::openbottle_dir() / "robot" /
                                (recording + "_" + std::to_string(trial) + "_success_7_10_17.csv"));
      const auto actions = action_sequence(log);
      real.push_back(std::move(log));
      SimulatedBottle sim(robot, world, bottle, Joints(robot.arm.natural_pose), &rng);
      for (size_t i = 0; i < actions.size(); ++i) run_action(robot, sim, actions[i], "recorded sequence");
      EXPECT_TRUE(sim.task_complete()) << recording << " trial " << trial << ": the recorded sequence opened the real bottle";
      simulated.push_back(sim.log());
    }
    const auto r = per_action_stats(real), s = per_action_stats(simulated);
    for (const auto& [action, rs] : r) {
      if (action == "approach") continue;  // its arm travel from an unrecorded start pose
      ASSERT_TRUE(s.count(action)) << recording << " " << action;
      const ChannelStats& ss = s.at(action);
      for (int c = 0; c < 7; ++c) {
        // The channels that carry the actions (axial force Fz, torque about the tool Tz, gripper)
        // must have their mean within one real standard deviation (plus a floor for the
        // readings' resolution); the others, which the model only approximates (configuration-
        // dependent errors of Baxter's wrench estimate), within 2.5. Spreads within a factor of 3.
        const bool informative = c == 2 || c == 5 || c == 6;
        const double floor = c == 6 ? 8.0 : (c < 3 ? 0.6 : 0.2);
        const double k = informative ? 1.0 : 2.5;
        EXPECT_LE(std::abs(ss.mean[c] - rs.mean[c]), k * rs.stddev[c] + floor)
            << recording << " " << action << " " << kChannels[c] << ": simulated " << ss.mean[c] << " +- " << ss.stddev[c]
            << ", real " << rs.mean[c] << " +- " << rs.stddev[c];
        if (c != 6 && rs.stddev[c] > floor) {  // the gripper's spread comes from its switching times
          EXPECT_LE(ss.stddev[c], 3 * rs.stddev[c] + floor) << recording << " " << action << " " << kChannels[c];
          EXPECT_GE(ss.stddev[c], rs.stddev[c] / 3 - floor) << recording << " " << action << " " << kChannels[c];
        }
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 7 * 15);
}

// The spread across executions of one action's mean gripper reading.
double spread_of_twist_reading(const std::vector<std::vector<SensorSample>>& logs) {
  std::vector<double> means;
  for (const auto& log : logs) means.push_back(per_action_stats({log}).at("twist").mean[6]);
  double m = 0, v = 0;
  for (double x : means) m += x / static_cast<double>(means.size());
  for (double x : means) v += (x - m) * (x - m) / static_cast<double>(means.size() - 1);
  return std::sqrt(v);
}

TEST(BaxterSensor, GripperReadingVariesAcrossExecutionsAsTheRealOne) {
  const RobotPrimitives& robot = test_robot();
  for (const auto& [recording, bottle] : std::vector<std::pair<std::string, std::string>>{
           {"bottle64", "compatibility/1"}, {"bottle69", "compatibility/5"}}) {
    std::vector<std::vector<SensorSample>> real, simulated;
    std::mt19937_64 rng(29);
    for (int trial = 1; trial <= 10; ++trial) {
      real.push_back(read_recording(pipe_test::openbottle_dir() / "robot" /
                                    (recording + "_" + std::to_string(trial) + "_success_7_10_17.csv")));
      SimulatedBottle sim(robot, test_world(), bottle, Joints(robot.arm.natural_pose), &rng);
      for (const auto& a : action_sequence(real.back())) run_action(robot, sim, a, "recorded sequence");
      simulated.push_back(sim.log());
    }
    const double r = spread_of_twist_reading(real), s = spread_of_twist_reading(simulated);
    EXPECT_GT(s, r / 3) << recording << ": simulated " << s << ", real " << r << " units";
    EXPECT_LT(s, 3 * r) << recording << ": simulated " << s << ", real " << r << " units";
  }
}

TEST(BaxterSensor, ReadsRecordingsAndNamesBadLines) {
  auto log = read_recording(pipe_test::openbottle_dir() / "robot" / "bottle64_1_success_7_10_17.csv");
  ASSERT_GT(log.size(), 5000u);
  EXPECT_EQ(log.front().label, "approach");
  EXPECT_EQ(action_sequence(log).front(), "approach");
  pipe_test::TempDir dir;
  std::ofstream(dir / "bad.csv") << "1,2,3,4,5,6,7,8,12,push\n1,2,x,4,5,6,7,8,12,push\n";
  try {
    read_recording(dir / "bad.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipeline::baxter
