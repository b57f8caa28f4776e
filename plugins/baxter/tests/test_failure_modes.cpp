// The original system's failure modes (world.failure): each changes the outcome it should, the
// hand-over's magnitude is the recordings', and the human sequences fail only through the modes.
#include "recordings.h"
#include "world_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace pipeline::baxter {
namespace {

bool has_event(const std::vector<std::string>& events, const std::string& what) {
  for (const auto& e : events)
    if (e.find(what) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

// mean +- 4 standard deviations of a binomial count: the range a fixed seed must land in.
struct CountRange {
  double low, high;
};
CountRange binomial_range(int n, double p) {
  const double mean = n * p, sd = std::sqrt(n * p * (1 - p));
  return {mean - 4 * sd, mean + 4 * sd};
}

TEST(BaxterFailureModes, HandoverFailureIsReadFromTheRecordedApproaches) {
  // All 41 recorded executions (30 in robot/, 11 in robot_feb17/, whose 01success holds two).
  std::vector<double> durations;
  for (const char* folder : {"robot", "robot_feb17"})
    for (const auto& f : std::filesystem::directory_iterator(pipe_test::openbottle_dir() / folder)) {
      if (f.path().extension() != ".csv") continue;
      for (double d : segment_durations(read_recording(f.path()), "approach")) durations.push_back(d);
    }
  const FailureModes& modes = test_world().failure;
  const HandoverEstimate e = estimate_handover(durations, modes.handover_attempt_time);
  EXPECT_EQ(e.approaches, 41);
  EXPECT_NEAR(e.single_grasp_duration, 24.3, 0.5) << "the cluster of single-grasp approaches, 22.0-25.5 s";
  EXPECT_EQ(e.failed_grasps, 27);
  EXPECT_NEAR(e.failure_probability(), modes.handover_failure, 0.005) << "the world's default is the recordings' rate";
}

TEST(BaxterFailureModes, TheWorldFileKeepsTheModes) {
  BottleWorld w = test_world();
  w.failure.handover_failure = 0.2;
  w.failure.handover_attempts = 3;
  w.failure.early_return = false;
  const pipe_test::TempDir dir;
  write_bottle_world(w, dir / "world.json");
  const auto back = read_bottle_world(dir / "world.json");
  EXPECT_DOUBLE_EQ(back->failure.handover_failure, 0.2);
  EXPECT_EQ(back->failure.handover_attempts, 3);
  EXPECT_FALSE(back->failure.early_return);
  EXPECT_TRUE(back->failure.cartesian_all_or_nothing);
}

TEST(BaxterFailureModes, HandoverAttemptsFollowTheirProbability) {
  const BottleWorld& w = test_world();
  const double p = w.failure.handover_failure;
  const int n = 20000, attempts = w.failure.handover_attempts;
  std::mt19937_64 rng(3);
  int without = 0, failures = 0;
  for (int i = 0; i < n; ++i) {
    const TrialPhysics t = TrialPhysics::draw(w, w.bottle("compatibility/5"), &rng);
    without += !t.bottle_in_hand;
    failures += t.handover_failures;
    if (t.bottle_in_hand) EXPECT_LT(t.handover_failures, attempts);
    else EXPECT_EQ(t.handover_failures, attempts);
  }
  const CountRange r = binomial_range(n, std::pow(p, attempts));
  EXPECT_GT(without, r.low);
  EXPECT_LT(without, r.high);
  double expected = 0;  // E[failed grasps] = sum over k of P(the first k grasps fail)
  for (int k = 1; k <= attempts; ++k) expected += std::pow(p, k);
  EXPECT_NEAR(failures / static_cast<double>(n), expected, 0.03);
  EXPECT_TRUE(TrialPhysics::draw(w, w.bottle("compatibility/5"), nullptr).bottle_in_hand) << "nominal physics";
}

TEST(BaxterFailureModes, AFailedHandoverLeavesNoCapToGrasp) {
  const RobotPrimitives& robot = test_robot();
  BottleWorld w = without_failure_modes();
  w.failure.handover = true;
  auto trial = [&](double failure) {
    w.failure.handover_failure = failure;
    std::mt19937_64 rng(8);
    SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), &rng);
    run_actions(robot, sim, kTwistWithoutPush, "test");
    return sim;
  };
  const SimulatedBottle held = trial(0.0), dropped = trial(1.0);
  EXPECT_TRUE(held.task_complete()) << joined(held.events());
  EXPECT_FALSE(dropped.task_complete());
  EXPECT_EQ(dropped.unscrewed(), 0.0);
  EXPECT_TRUE(has_event(dropped.events(), "closed the gripper on nothing")) << joined(dropped.events());
  // Five failed grasps of 6 s each before the left arm moves.
  const double longer = segment_durations(dropped.log(), "approach")[0] - segment_durations(held.log(), "approach")[0];
  EXPECT_NEAR(longer, w.failure.handover_attempts * w.failure.handover_attempt_time, 0.02);
  // Every trial begins with the hand-over, whatever its first motion (the trajectory baseline's too).
  w.failure.handover_failure = 1.0;
  std::mt19937_64 rng(9);
  SimulatedBottle replay(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), &rng);
  TrajectoryBuilder b(robot, replay.grasp_pose(), {replay.joints(), false});
  b.wait(1.0, "trajectory");
  replay.run(b.build());
  EXPECT_NEAR(replay.log().back().time, 1.0 + w.failure.handover_attempts * w.failure.handover_attempt_time, 0.05);
}

TEST(BaxterFailureModes, ARefusedCartesianPathMovesNothingAndTheTrialGoesOn) {
  // Raise the cap until the 9 cm pull leaves the arm's reach while the approach still gets there.
  const RobotPrimitives& robot = test_robot();
  const ArmModel arm(robot.arm);
  const Actions before_pull{"approach", "grasp_right", "twist"};
  BottleWorld w = without_failure_modes();
  bool found = false;
  for (double z = 0.10; z < 0.70 && !found; z += 0.02) {
    w.physics.cap_position.z() = z;
    SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
    try {
      run_actions(robot, sim, before_pull, "test");
    } catch (const Unreachable&) {
      break;  // the cap itself is out of reach: higher is no better
    }
    try {
      run_action(robot, sim, "pull", "test");
    } catch (const Unreachable&) {
      found = true;
    }
  }
  ASSERT_TRUE(found) << "no cap height where the pull alone is out of reach";
  SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
  ArmServer server;
  server.modes.cartesian_all_or_nothing = true;
  run_actions(robot, sim, before_pull, "test", server);
  const double z_before = arm.tool(sim.joints()).translation().z();
  ASSERT_NO_THROW(run_action(robot, sim, "pull", "test", server));
  EXPECT_NEAR(arm.tool(sim.joints()).translation().z(), z_before, 1e-6) << "the gripper stays 9 cm short of its target";
  ASSERT_EQ(server.refused.size(), 1u);
  EXPECT_NE(server.refused[0].find("pull"), std::string::npos) << server.refused[0];
  EXPECT_FALSE(sim.task_complete()) << "the unscrewed lid is still on";
  EXPECT_NO_THROW(run_action(robot, sim, "ungrasp_right", "test", server)) << "the trial goes on";
}

TEST(BaxterFailureModes, EarlyReturnLetsTheNextCommandComeDuringTheMotion) {
  // An arm twenty times slower than Baxter's limits: its approach outlasts the 5 s sleep and the
  // pause, so with early return grasp_right closes the fingers before they reach the cap.
  RobotPrimitives slow = test_robot();
  slow.arm.velocity_limits *= 0.05;
  const BottleWorld w = without_failure_modes();
  auto trial = [&](const RobotPrimitives& robot, bool early) {
    SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
    ArmServer server;
    server.modes.early_return = early;
    run_actions(robot, sim, kTwistWithoutPush, "test", server);
    return sim;
  };
  const SimulatedBottle waits = trial(slow, false), returns = trial(slow, true);
  EXPECT_TRUE(waits.task_complete()) << joined(waits.events());
  EXPECT_FALSE(returns.task_complete());
  EXPECT_FALSE(has_event(returns.events(), "fingers closed on the cap")) << joined(returns.events());
  // At Baxter's own limits every motion ends within the sleeps after it: the outcome is the
  // same, and each action lasts its sleeps (the twist 1 + 6 s + the 2 s pause) instead of motion + sleeps.
  const SimulatedBottle baxter_waits = trial(test_robot(), false), baxter_returns = trial(test_robot(), true);
  EXPECT_TRUE(baxter_returns.task_complete()) << joined(baxter_returns.events());
  const double twist = segment_durations(baxter_returns.log(), "twist")[0];
  EXPECT_NEAR(twist, 9.0, 0.02);
  EXPECT_GT(segment_durations(baxter_waits.log(), "twist")[0], twist + 0.5);
}

// Trials of a human sequence, split by whether the hand-over got the bottle.
struct Outcomes {
  int trials = 0, opened = 0, without_bottle = 0, opened_without_bottle = 0;
  int failed_with_bottle() const { return trials - without_bottle - (opened - opened_without_bottle); }
};
Outcomes run_trials_of(const BottleWorld& w, const std::string& bottle, const Actions& actions, int trials, uint64_t seed) {
  const RobotPrimitives& robot = test_robot();
  std::mt19937_64 rng(seed);
  Outcomes o;
  for (int i = 0; i < trials; ++i) {
    SimulatedBottle sim(robot, w, bottle, Joints(robot.arm.natural_pose), &rng);
    ArmServer server;
    server.modes = arm_server_modes(w.failure);
    run_actions(robot, sim, actions, "test", server);
    ++o.trials;
    o.opened += sim.task_complete();
    o.without_bottle += !sim.physics().bottle_in_hand;
    o.opened_without_bottle += !sim.physics().bottle_in_hand && sim.task_complete();
  }
  return o;
}

TEST(BaxterFailureModes, HumanSequencesOpenBelowHundredPercentWithTheModesOn) {
  // Two sources of failure at the measured magnitudes: the hand-over, whose grasps all fail in
  // p^5 of the trials, and the physical noise (cap position, friction, squeeze, thresholds, tab
  // angle), measured here with the hand-over off. The failures with the modes on must be what
  // these two rates predict, and each bottle's human sequence must fail in some trials.
  const BottleWorld& w = test_world();
  BottleWorld without_handover = w;
  without_handover.failure.handover = false;
  const int per_bottle = 300;
  Outcomes all, noise;
  for (const auto& [bottle, actions] : human_sequences()) {
    const Outcomes o = run_trials_of(w, bottle, actions, per_bottle, 31);
    const Outcomes n = run_trials_of(without_handover, bottle, actions, per_bottle, 32);
    EXPECT_LT(o.opened, per_bottle) << bottle;
    std::cout << bottle << ": the human sequence opened " << o.opened << " of " << per_bottle << " trials with the modes on ("
              << o.without_bottle << " without the bottle), " << n.opened << " with the hand-over off\n";
    all.trials += o.trials, all.opened += o.opened, all.without_bottle += o.without_bottle;
    all.opened_without_bottle += o.opened_without_bottle;
    noise.trials += n.trials, noise.opened += n.opened;
  }
  EXPECT_EQ(all.opened_without_bottle, 0) << "without the bottle in the hand nothing opens";
  const CountRange handover = binomial_range(all.trials, std::pow(w.failure.handover_failure, w.failure.handover_attempts));
  EXPECT_GT(all.without_bottle, handover.low);
  EXPECT_LT(all.without_bottle, handover.high);
  // The trials that got the bottle fail as often as those of the hand-over-free world (two
  // proportions, within 4 standard deviations of their difference).
  const int with_bottle = all.trials - all.without_bottle;
  const double q_all = all.failed_with_bottle() / static_cast<double>(with_bottle);
  const double q_noise = (noise.trials - noise.opened) / static_cast<double>(noise.trials);
  const double q = (all.failed_with_bottle() + noise.trials - noise.opened) / static_cast<double>(with_bottle + noise.trials);
  EXPECT_LT(std::abs(q_all - q_noise), 4 * std::sqrt(q * (1 - q) * (1.0 / with_bottle + 1.0 / noise.trials)))
      << q_all << " against " << q_noise;
}

TEST(BaxterFailureModes, HumanSequencesAlwaysOpenWithTheModesOff) {
  for (const auto& [bottle, actions] : human_sequences())
    EXPECT_EQ(opened_in(without_failure_modes(), bottle, actions, 40, 21), 40) << bottle;
}

TEST(BaxterFailureModes, ALargeCapPoseErrorMakesHumanSequencesFail) {
  // A cap position error as large as the fingers' reach: the failures come from the mode.
  BottleWorld large = without_failure_modes();
  large.physics.pose_error = 0.015;
  int failed = 0;
  for (const auto& [bottle, actions] : human_sequences()) failed += 20 - opened_in(large, bottle, actions, 20, 23);
  EXPECT_GT(failed, 0) << "of 100 trials with a 15 mm cap position error";
}

}  // namespace
}  // namespace pipeline::baxter
