// The ten primitives on a small lid-like cylinder (the test makes its own mesh): each exerts
// the force its motion implies, and the result maps onto the input surface's vertices.
#include <gtest/gtest.h>

#include "primitives.h"
#include "shapes.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>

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
  PrimitiveForces result = simulate_primitives(mesh, lid.faces, setup);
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
  // Moving the gripper drags the lid with it (friction): the net force follows the motion.
  EXPECT_GT(by["a1"]->total_force.x(), 0.1);
  EXPECT_LT(by["a2"]->total_force.x(), -0.1);
  EXPECT_GT(by["a3"]->total_force.y(), 0.1);
  EXPECT_LT(by["a4"]->total_force.y(), -0.1);
  EXPECT_GT(by["a5"]->total_force.z(), 0.1);
  EXPECT_LT(by["a6"]->total_force.z(), -0.1);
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
