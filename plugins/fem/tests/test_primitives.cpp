// The ten primitives on a small lid-like cylinder (the test makes its own mesh): each exerts
// the force its motion implies, and the result maps onto the input surface's vertices.
#include <gtest/gtest.h>

#include "primitives.h"
#include "series_spring.h"
#include "shapes.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>
#include <pipe/vocab/bottle_world.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace pipeline::fem {
namespace {

TEST(FemPrimitives, TenPrimitivesOnACylinder) {
  Surface lid = cylinder_surface(0.015, 0.02, 32, 6, 4);
  TetgenOptions options;
  options.max_volume = 4e-8;
  TetMesh mesh = tetrahedralize(lid.vertices, lid.faces, lid.markers, "lid", options).mesh;
  PrimitiveSetup setup;
  setup.steps = 1;
  std::vector<PrimitiveStats> stats;
  PrimitiveForces result = simulate_primitives(mesh, lid.faces, setup, {}, &stats);
  ASSERT_EQ(result.primitives.size(), 10u);
  EXPECT_EQ(result.vertices.rows(), lid.vertices.rows());
  std::map<std::string, const PrimitiveForce*> by;
  for (const auto& p : result.primitives) {
    by[p.primitive] = &p;
    EXPECT_EQ(p.force.rows(), lid.vertices.rows());
    EXPECT_NEAR(p.force.colwise().sum().norm(), p.total_force.norm(), 1e-9 * (1 + p.total_force.norm()));
    EXPECT_LT(p.relative_residual, 1e-6);
  }
  // The grasp squeezes along x. Moving along y keeps about the grasp's squeeze; closing
  // squeezes harder, opening lets go.
  auto squeeze = [](const PrimitiveForce& p) {
    double s = 0;
    for (Eigen::Index v = 0; v < p.force.rows(); ++v) s += std::abs(p.force(v, 0));
    return s;
  };
  EXPECT_GT(squeeze(*by["a10"]), 1.5 * squeeze(*by["a3"]));
  EXPECT_LT(squeeze(*by["a9"]), 0.3 * squeeze(*by["a3"]));
  // Moving the gripper drags the lid with it (friction, and the palm for -z): the net force
  // changes from the grasp's along the motion.
  ASSERT_EQ(stats.size(), 10u);
  EXPECT_GT(stats[0].force_change.x(), 0.1);
  EXPECT_LT(stats[1].force_change.x(), -0.1);
  EXPECT_GT(stats[2].force_change.y(), 0.1);
  EXPECT_LT(stats[3].force_change.y(), -0.1);
  EXPECT_GT(stats[4].force_change.z(), 0.1);
  EXPECT_LT(stats[5].force_change.z(), -0.1);
  // The arm's spring in series: each move's force changed from the grasp's by what the spring,
  // stretched by the command less the gripper's travel, carries; the lid is far stiffer than the
  // arm, so the gripper moves a small part of the 10 mm and the change is about k x 10 mm = 4.5 N.
  for (size_t m = 0; m < 6; ++m) {
    const PrimitiveStats& s = stats[m];
    const Eigen::Vector3d along = primitive_dictionary(setup)[m].translation.normalized();
    const double spring = setup.arm_stiffness * (setup.translation_step - s.travel);
    EXPECT_TRUE(s.compliant);
    EXPECT_NEAR(s.force_change.dot(along), spring, setup.compliance_tolerance * setup.arm_stiffness * setup.translation_step)
        << result.primitives[m].primitive;
    EXPECT_GT(s.travel, 0.0);
    EXPECT_LT(s.travel, 0.05 * setup.translation_step) << result.primitives[m].primitive;
    EXPECT_GE(s.compliance_solves, 2);
  }
  for (size_t m = 6; m < 10; ++m) EXPECT_FALSE(stats[m].compliant);
  // Squeezed, the lid bulges against the palm; the arm lets the gripper rise until its spring
  // carries the lid's push, which is then of the order of k x the rise, not tens of newtons.
  const PrimitiveStats& grasp = stats[0];
  EXPECT_GT(grasp.grasp_lift, 0.0);
  EXPECT_NEAR(grasp.grasp_force.z(), -setup.arm_stiffness * grasp.grasp_lift,
              setup.compliance_tolerance * setup.arm_stiffness * setup.translation_step);
  EXPECT_LT(grasp.grasp_force.norm(), 1.0);
  // Turning the gripper twists the lid the same way.
  EXPECT_LT(by["a7"]->total_torque.z(), -1e-4);
  EXPECT_GT(by["a8"]->total_torque.z(), 1e-4);
  // Simulated two at a time, the primitives give the very same forces, in the same order.
  setup.threads = 2;
  const PrimitiveForces parallel = simulate_primitives(mesh, lid.faces, setup);
  ASSERT_EQ(parallel.primitives.size(), result.primitives.size());
  for (size_t m = 0; m < result.primitives.size(); ++m) {
    EXPECT_EQ(parallel.primitives[m].primitive, result.primitives[m].primitive);
    EXPECT_EQ(parallel.primitives[m].force, result.primitives[m].force) << result.primitives[m].primitive;
  }
}

TEST(FemPrimitives, TurnsFromThePressHoldItWhileTheyTurn) {
  // turns_from_press: a7 and a8 first press down as a6 does and turn holding the press (the
  // original robot twists right after its push). Their force on the lid is then a6's press (its
  // downward total within a fifth) with the turn's torque; from the grasp alone they press far
  // less. The other primitives do not change.
  Surface lid = cylinder_surface(0.015, 0.02, 16, 4, 3);
  TetgenOptions options;
  options.max_volume = 2e-7;  // coarser than above: two full runs of the ten
  TetMesh mesh = tetrahedralize(lid.vertices, lid.faces, lid.markers, "lid", options).mesh;
  PrimitiveSetup setup;
  setup.steps = 1;
  setup.arm_stiffness = 0;
  setup.translation_step = 0.002;
  const PrimitiveForces grasped = simulate_primitives(mesh, lid.faces, setup);
  setup.turns_from_press = true;
  const PrimitiveForces pressed = simulate_primitives(mesh, lid.faces, setup);
  ASSERT_EQ(pressed.primitives.size(), 10u);
  const PrimitiveForce& press = pressed.primitives[5];
  ASSERT_EQ(press.primitive, "a6");
  ASSERT_LT(press.total_force.z(), 0);
  for (size_t m : {6u, 7u}) {
    const PrimitiveForce& turn = pressed.primitives[m];
    EXPECT_NEAR(turn.total_force.z(), press.total_force.z(), 0.2 * std::abs(press.total_force.z())) << turn.primitive;
    EXPECT_GT(grasped.primitives[m].total_force.z(), 0.5 * press.total_force.z()) << turn.primitive;
    EXPECT_EQ(std::signbit(turn.total_torque.z()), std::signbit(grasped.primitives[m].total_torque.z())) << turn.primitive;
    EXPECT_EQ(turn.description.rfind("press 2 mm, then rotate ", 0), 0u) << turn.description;
    EXPECT_EQ(grasped.primitives[m].description.rfind("rotate ", 0), 0u) << grasped.primitives[m].description;
  }
  EXPECT_LT(pressed.primitives[6].total_torque.z(), -1e-4);
  EXPECT_GT(pressed.primitives[7].total_torque.z(), 1e-4);
  for (size_t m : {0u, 1u, 2u, 3u, 4u, 5u, 8u, 9u})
    EXPECT_EQ(pressed.primitives[m].force, grasped.primitives[m].force) << pressed.primitives[m].primitive;
  setup.arm_stiffness = 450;
  try {
    simulate_primitives(mesh, lid.faces, setup);
    ADD_FAILURE() << "a compliant arm with turns_from_press was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("turns_from_press"), std::string::npos) << e.what();
  }
}

TEST(FemPrimitives, OnTheLidMechanismAPressGivesTheSpringsForceAndATurnTheThreadsTorque) {
  // The lid on its lock (lid_mount.h) instead of clamped: a rigid 1 mm press moves it against its
  // 2000 N/m spring, so the pads and palm push with about 2 N, not with this lid's axial
  // stiffness (E A / h, some 7e5 N/m); a turn from that press turns it against the thread's
  // torque. The force on the lid is what its mount reacts with (the spring's preload carries the
  // lid's weight). The thread's 0.3 N m is the vocabulary's BottleSpec default, which this small
  // lid's grip can carry (the mirroring bottles' 1.5 N m would slip its pads).
  Surface lid = cylinder_surface(0.015, 0.02, 16, 4, 3);
  TetgenOptions options;
  options.max_volume = 2e-7;
  TetMesh mesh = tetrahedralize(lid.vertices, lid.faces, lid.markers, "lid", options).mesh;
  PrimitiveSetup setup;
  setup.steps = 1;
  setup.arm_stiffness = 0;
  setup.translation_step = 0.001;
  setup.turns_from_press = true;
  const BottleSpec spec;
  const LidMechanism lock{spec.lid_stiffness, spec.lid_travel, spec.thread_torque};
  setup.lid_mechanism = lock;
  std::vector<PrimitiveStats> stats;
  const PrimitiveForces mounted = simulate_primitives(mesh, lid.faces, setup, {}, &stats);
  ASSERT_EQ(mounted.primitives.size(), 10u);
  for (size_t m : {5u, 6u, 7u}) {
    const PrimitiveForce& p = mounted.primitives[m];
    const LidMount::Reaction& r = stats[m].support;
    // The spring's change from rest (its preload is the weight) is the press on the lid.
    EXPECT_NEAR(-p.total_force.z(), lock.stiffness * r.drop, 0.01 * lock.stiffness * r.drop) << p.primitive;
    // From the grasp the lid follows the gripper nearly whole (the pads' friction carries it down).
    const double pressed = r.drop - stats[m].grasp_support.drop;
    EXPECT_GT(pressed, 0.8 * setup.translation_step) << p.primitive;
    EXPECT_LT(pressed, setup.translation_step) << p.primitive;
  }
  EXPECT_NEAR(mounted.primitives[6].total_torque.z(), -lock.thread_torque, 0.03 * lock.thread_torque);
  EXPECT_NEAR(mounted.primitives[7].total_torque.z(), lock.thread_torque, 0.03 * lock.thread_torque);
  EXPECT_NEAR(stats[6].support.torque, lock.thread_torque, 0.03 * lock.thread_torque);
  EXPECT_NEAR(stats[7].support.torque, -lock.thread_torque, 0.03 * lock.thread_torque);
}

TEST(FemPrimitives, SeriesSpringBalancesAContactThatFirstHasToClose) {
  // An object that resists only after a 50 um gap, then with 1e6 N/m, against a 450 N/m arm
  // commanded 10 mm: the balance is k (t - s) = K (s - gap).
  const double k = 450, K = 1e6, gap = 5e-5, command = 0.01, tolerance = 0.01 * k * command;
  std::vector<double> calls;
  auto imbalance = [&](double travel) {
    calls.push_back(travel);
    return K * std::max(0.0, travel - gap) - k * (command - travel);
  };
  const SpringBalance b = balance_series_spring("test", imbalance, -k * command, command, 6e-5, tolerance, 30);
  EXPECT_NEAR(b.travel, (k * command + K * gap) / (K + k), tolerance / K);
  EXPECT_LE(std::abs(b.imbalance), tolerance);
  EXPECT_EQ(calls.back(), b.travel);  // the simulation's last state is the balance
  EXPECT_EQ(b.solves, static_cast<int>(calls.size()));
  EXPECT_LE(b.solves, 12);
  // The cap is an error that names the primitive and gives the history.
  try {
    balance_series_spring("a6 (move -z)", imbalance, -k * command, command, 1e-7, tolerance, 3);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a6 (move -z): the arm's spring and the object did not balance within 3"),
              std::string::npos)
        << e.what();
  }
  // An object that pulls the gripper along cannot be balanced by the spring.
  EXPECT_THROW(balance_series_spring("pull", [&](double t) { return -1.0 - k * (command - t); }, -k * command - 1,
                                     command, 1e-3, tolerance, 30),
               Error);
}

TEST(FemPrimitives, ObjectWiderThanTheStrokeIsAnError) {
  Surface lid = cylinder_surface(0.05, 0.02, 24, 2, 2);
  TetgenOptions options;
  options.max_volume = 1e-5;
  options.preserve_surface = false;  // too coarse a surface for -Y; the added surface vertices map back
  TetMesh mesh = tetrahedralize(lid.vertices, lid.faces, lid.markers, "wide", options).mesh;
  try {
    simulate_primitives(mesh, lid.faces, PrimitiveSetup{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than the gripper's 85.0 mm stroke"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pipeline::fem
