// Lock mechanics of the simulated bottles: outcomes follow from forces, not from scripts.
#include "action_runner.h"
#include "bottle_sim.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <set>

namespace pipeline::baxter {
namespace {

struct Outcome {
  bool opened;
  double unscrewed;
  std::vector<std::string> events;
};

Outcome run(const std::string& bottle, const Actions& actions, std::mt19937_64* rng = nullptr) {
  const RobotPrimitives& robot = test_robot();
  SimulatedBottle sim(robot, test_world(), bottle, Joints(robot.arm.natural_pose), rng);
  run_actions(robot, sim, actions, "test");
  return {sim.task_complete(), sim.unscrewed(), sim.events()};
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

const Actions kPushTwistOnce{"approach", "push", "twist", "pull"};
const Actions kPushTwistTwice{"approach", "push", "twist", "neutral", "move", "push", "twist", "pull"};

TEST(BaxterWorld, TwistWithoutPushNeverOpensBottle1) {
  const Outcome nominal = run("compatibility/1", kTwistWithoutPush);
  EXPECT_FALSE(nominal.opened) << joined(nominal.events);
  EXPECT_DOUBLE_EQ(nominal.unscrewed, 0.0) << "the outer shell ratchets, the thread does not turn";
  std::mt19937_64 rng(5);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(run("compatibility/1", kTwistWithoutPush, &rng).opened);
}

TEST(BaxterWorld, Bottle1NeedsTwoPushAndTwistTurns) {
  const Outcome once = run("compatibility/1", kPushTwistOnce);
  EXPECT_FALSE(once.opened) << joined(once.events);
  EXPECT_GT(once.unscrewed, 2.5);
  const Outcome twice = run("compatibility/1", kPushTwistTwice);
  EXPECT_TRUE(twice.opened) << joined(twice.events);
}

TEST(BaxterWorld, OnePushAndTwistOpensBottle3) {
  const Outcome o = run("compatibility/3", kPushTwistOnce);
  EXPECT_TRUE(o.opened) << joined(o.events);
  EXPECT_FALSE(run("compatibility/3", {"approach", "grasp_right", "twist", "pull"}).opened);
}

TEST(BaxterWorld, PinchOpensBottle2AndAPressNeverDoes) {
  const Outcome pinch = run("compatibility/2", {"approach", "pinch", "twist", "pull"});
  EXPECT_TRUE(pinch.opened) << joined(pinch.events);
  EXPECT_TRUE(run("compatibility/2", kPinchTwist).opened);
  // A press closes the gripper with the grasp's force: it does not squeeze the tabs hard enough,
  // wherever they are, and neither does a plain grasp.
  const Actions press{"approach", "push", "twist", "neutral", "move", "push", "twist", "pull"};
  const Outcome push = run("compatibility/2", press);
  EXPECT_FALSE(push.opened) << joined(push.events);
  EXPECT_DOUBLE_EQ(push.unscrewed, 0.0);
  EXPECT_EQ(opened_in(test_world(), "compatibility/2", press, 20, 3), 0);
  EXPECT_EQ(opened_in(test_world(), "compatibility/2", kTwistWithoutPush, 20, 4), 0);
}

TEST(BaxterWorld, TabAngleIsRandomAndPinchingFingersSlipRoundToTheTabs) {
  // The tabs' angle to the fingers is drawn per trial over the half turn; the squeezing fingers
  // slip round the locked lid until they reach the tabs, which costs part of the twist: when the
  // tabs are far, the first twist does not clear the lugs and the human sequence fails.
  const RobotPrimitives& robot = test_robot();
  std::mt19937_64 rng(11);
  std::set<int> sectors;
  int near = 0, near_opened = 0;
  for (int i = 0; i < 16; ++i) {
    SimulatedBottle sim(robot, test_world(), "compatibility/2", Joints(robot.arm.natural_pose), &rng);
    const double tab = sim.physics().tab_offset;
    sectors.insert(static_cast<int>(std::floor((tab + M_PI / 2) / (M_PI / 4))));
    run_actions(robot, sim, kPinchTwist, "test");
    if (std::abs(tab) < sim.bottle().tab_half_width) ++near, near_opened += sim.task_complete();
  }
  EXPECT_GE(sectors.size(), 3u) << "the tab angle is drawn over the half turn";
  ASSERT_GT(near, 0);
  EXPECT_EQ(near_opened, near) << "tabs within reach of the fingers: the pinch opens";
}

TEST(BaxterWorld, TwistWithoutUnlockingNeverOpensALockedBottle) {
  for (const auto& b : test_world().bottles) {
    if (b.lock == LockType::None) continue;
    const Outcome nominal = run(b.id(), kTwistWithoutPush);
    EXPECT_FALSE(nominal.opened) << b.id() << "\n" << joined(nominal.events);
    EXPECT_DOUBLE_EQ(nominal.unscrewed, 0.0) << b.id();
    EXPECT_EQ(opened_in(test_world(), b.id(), kTwistWithoutPush, 10, 7), 0) << b.id();
  }
}

TEST(BaxterWorld, PressTorqueAndSqueezeShareOneFrictionLimit) {
  // Friction that carries the thread torque with room only for a light axial load: a grasp
  // turns the lid of the bottle without a lock, a press adds an axial load that leaves too
  // little of the friction ellipse for the torque.
  const RobotPrimitives& robot = test_robot();
  const BottleSpec& b = test_world().bottle("compatibility/5");
  SimulatedBottle pressed(robot, test_world(), "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, pressed, {"approach", "push"}, "test");
  const double axial = pressed.axial_force(), tangential = b.thread_torque / (b.cap_diameter / 2);
  ASSERT_GT(axial, 2.0);
  BottleWorld w = test_world();
  for (auto& x : w.bottles) x.friction = std::sqrt(tangential * tangential + axial * axial / 2) / (2 * robot.gripper.force);
  SimulatedBottle grasp(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, grasp, {"approach", "grasp_right", "twist"}, "test");
  EXPECT_GT(grasp.unscrewed(), 2.0) << joined(grasp.events());
  SimulatedBottle press(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, press, {"approach", "push", "twist"}, "test");
  EXPECT_LT(press.unscrewed(), 0.5) << joined(press.events());
}

TEST(BaxterWorld, NoLockBottleOpensWithGraspTwistPull) {
  EXPECT_TRUE(run("compatibility/5", {"approach", "grasp_right", "twist", "pull"}).opened);
  EXPECT_FALSE(run("compatibility/5", {"approach", "grasp_right", "pull"}).opened) << "pull alone does not unscrew";
}

TEST(BaxterWorld, GripSlipsWhenFrictionCannotCarryTheThreadTorque) {
  BottleWorld w = test_world();
  for (auto& b : w.bottles) b.friction = 0.1;  // 2 * 0.1 * 100 N * 0.025 m = 0.5 N m < 1.5 N m
  const RobotPrimitives& robot = test_robot();
  SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, sim, {"approach", "grasp_right", "twist", "pull"}, "test");
  EXPECT_FALSE(sim.task_complete());
  bool slipped = false;
  for (const auto& e : sim.events()) slipped = slipped || e.find("grip slip") != std::string::npos;
  EXPECT_TRUE(slipped) << joined(sim.events());
}

TEST(BaxterWorld, PushForceComesFromArmStiffnessAndLidSpring) {
  const RobotPrimitives& robot = test_robot();
  SimulatedBottle sim(robot, test_world(), "compatibility/3", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, sim, {"approach", "push"}, "test");
  const BottleSpec& b = sim.bottle();
  const double k = test_world().physics.arm_stiffness;
  const double lid = std::min(b.lid_travel, k * 0.010 / (k + b.lid_stiffness));
  EXPECT_NEAR(sim.axial_force(), k * (0.010 - lid) + b.taper * robot.gripper.force, 0.05);
  EXPECT_GT(sim.axial_force(), b.push_threshold);
}

TEST(BaxterWorld, ExecutionNoiseComesFromPhysicsAndIsSeeded) {
  std::mt19937_64 a(42), b(42);
  const Outcome x = run("compatibility/3", kPushTwistOnce, &a), y = run("compatibility/3", kPushTwistOnce, &b);
  EXPECT_EQ(x.opened, y.opened);
  EXPECT_EQ(x.events, y.events);
  // A large cap position error makes the fingers miss the cap: a failure of execution.
  BottleWorld w = test_world();
  w.physics.pose_error = 0.05;
  const RobotPrimitives& robot = test_robot();
  int missed = 0;
  std::mt19937_64 rng(1);
  for (int i = 0; i < 6; ++i) {
    SimulatedBottle sim(robot, w, "compatibility/5", Joints(robot.arm.natural_pose), &rng);
    run_actions(robot, sim, {"approach", "grasp_right", "twist", "pull"}, "test");
    missed += !sim.task_complete();
  }
  EXPECT_GE(missed, 3);
}

TEST(BaxterWorld, UnknownBottleIsNamed) {
  const RobotPrimitives& robot = test_robot();
  try {
    SimulatedBottle sim(robot, test_world(), "compatibility/9", Joints(robot.arm.natural_pose), nullptr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("compatibility/9"), std::string::npos);
  }
}

}  // namespace
}  // namespace pipeline::baxter
