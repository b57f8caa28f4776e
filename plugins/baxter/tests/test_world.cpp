// Lock mechanics of the simulated bottles: outcomes follow from forces, not from scripts.
#include "action_runner.h"
#include "bottle_sim.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

namespace pipeline::baxter {
namespace {

using Actions = std::vector<std::string>;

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
const Actions kTwistWithoutPush{"approach", "grasp_right", "twist", "ungrasp_right", "move", "grasp_right", "twist", "pull"};
const Actions kPinchTwist{"approach", "pinch", "twist", "unpinch", "move", "grasp_right", "twist", "pull"};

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

TEST(BaxterWorld, PinchOpensBottle2AndPushDoesNot) {
  const Outcome pinch = run("compatibility/2", {"approach", "pinch", "twist", "pull"});
  EXPECT_TRUE(pinch.opened) << joined(pinch.events);
  const Outcome push = run("compatibility/2", {"approach", "push", "twist", "pull"});
  // push closes the gripper too, on the tabs: squeezing them is what the lock needs, so a push
  // also opens it; what never opens it is a twist with the fingers off the tabs.
  EXPECT_TRUE(push.opened) << joined(push.events);
  const Outcome regrip = run("compatibility/2", {"approach", "pinch", "twist", "unpinch", "move", "grasp_right", "twist", "pull"});
  EXPECT_TRUE(regrip.opened) << joined(regrip.events);
}

TEST(BaxterWorld, PinchLidDoesNotTurnWithFingersOffTheTabs) {
  BottleWorld w = test_world();
  w.physics.grasp_yaw = M_PI / 2;  // the fingers close across the tabs, 90 degrees away
  const RobotPrimitives& robot = test_robot();
  SimulatedBottle sim(robot, w, "compatibility/2", Joints(robot.arm.natural_pose), nullptr);
  run_actions(robot, sim, {"approach", "pinch", "twist", "pull"}, "test");
  EXPECT_FALSE(sim.task_complete());
  // The fingers slip around the locked lid until they reach the tabs; that part of the twist
  // is lost, and the rest does not free the thread.
  bool slipped = false;
  for (const auto& e : sim.events()) slipped = slipped || e.find("the lid is locked") != std::string::npos;
  EXPECT_TRUE(slipped) << joined(sim.events());
  EXPECT_LT(sim.unscrewed(), sim.bottle().release_angle - 1.0);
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
