// Level-set contact: the OpenVDB distance field, force balance of a block pressed by a rigid
// plate, and Coulomb friction (sticking below mu, never above it when sliding).
#include <gtest/gtest.h>

#include "boundary.h"
#include "contact_points.h"
#include "contact_simulation.h"
#include "level_set.h"
#include "shapes.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>

#include <cmath>

namespace pipeline::fem {
namespace {

constexpr double kSide = 0.02;  // the block is a 20 mm cube on a fixed base

struct PressedBlock {
  TetMesh mesh;
  std::unique_ptr<ElasticBody> body;
  std::unique_ptr<StaticSolver> solver;
  std::unique_ptr<LevelSet> plate;
  std::unique_ptr<ContactSimulation> sim;
  Eigen::VectorXd x;
  std::vector<Eigen::Index> base;

  explicit PressedBlock(double friction, int max_lagged_updates = 4, double coulomb_tolerance = 1e-4,
                        double contact_spacing = ContactOptions{}.contact_spacing, double plate_width = 0.04,
                        double plate_x = kSide / 2) {
    Surface s = box_surface({0, 0, 0}, {kSide, kSide, kSide}, {4, 4, 4});
    TetgenOptions options;
    options.max_volume = 0.3 * std::pow(kSide / 4, 3);
    mesh = tetrahedralize(s.vertices, s.faces, s.markers, "block", options).mesh;
    body = std::make_unique<ElasticBody>(mesh, NeoHookean::from_young_poisson(1e6, 0.3));
    solver = std::make_unique<StaticSolver>(*body);
    base = face_vertices(mesh, faces_with_marker(mesh, 5));
    for (Eigen::Index v : base)
      for (int a = 0; a < 3; ++a) solver->prescribe(3 * v + a, mesh.vertices(v, a));
    // A plate_width (x) by 40 mm (y) by 5 mm plate in its own frame, its lower face at z = 0.
    Surface p = box_surface({-plate_width / 2, -0.02, 0}, {plate_width / 2, 0.02, 0.005}, {1, 1, 1});
    plate = std::make_unique<LevelSet>(p.vertices, p.faces, 2.5e-4, 1e-3);
    ContactOptions contact;
    contact.dhat = 5e-4;
    contact.friction = friction;
    contact.max_lagged_updates = max_lagged_updates;
    contact.coulomb_tolerance = coulomb_tolerance;
    contact.contact_spacing = contact_spacing;
    contact.newton.relative_tolerance = 1e-10;
    RigidPose start;
    start.translation = {plate_x, kSide / 2, kSide + 0.8 * contact.dhat};
    sim = std::make_unique<ContactSimulation>(mesh, *solver, std::vector<const LevelSet*>{plate.get()},
                                              std::vector<RigidPose>{start}, contact);
    x = body->rest_positions();
  }
  StepStats move_plate(const Eigen::Vector3d& by) {
    RigidPose target = sim->poses()[0];
    target.translation += by;
    return sim->step(x, {target});
  }
  Eigen::Vector3d total_contact_force() const {
    const Eigen::VectorXd f = sim->contact_forces(x);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (Eigen::Index v = 0; v < body->vertex_count(); ++v) total += f.segment<3>(3 * v);
    return total;
  }
  Eigen::Vector3d base_reaction() const {
    const Eigen::VectorXd g = solver->gradient(x);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (Eigen::Index v : base) total += g.segment<3>(3 * v);
    return total;
  }
};

TEST(FemLevelSet, DistanceAndNormalOfABox) {
  Surface s = box_surface({0, 0, 0}, {0.01, 0.02, 0.03}, {1, 1, 1});
  LevelSet level_set(s.vertices, s.faces, 2e-4, 1e-3);
  Eigen::Vector3d n;
  EXPECT_NEAR(level_set.distance({0.005, 0.01, 0.0304}, &n), 4e-4, 2e-5);  // above the top face
  EXPECT_NEAR(n.normalized().z(), 1.0, 1e-3);
  EXPECT_NEAR(level_set.distance({0.0103, 0.01, 0.015}, &n), 3e-4, 2e-5);  // beside the x = hi face
  EXPECT_NEAR(n.normalized().x(), 1.0, 1e-3);
  EXPECT_LT(level_set.distance({0.005, 0.01, 0.0297}), 0);  // inside
  EXPECT_NEAR(level_set.distance({0.005, 0.01, 0.05}), 1e-3, 1e-9);  // beyond the band
  // The gradient is that of the interpolated field: compare with its finite differences.
  const Eigen::Vector3d p(0.00512, 0.01031, 0.03023);
  level_set.distance(p, &n);
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    h(a) = 1e-7;
    EXPECT_NEAR((level_set.distance(p + h) - level_set.distance(p - h)) / 2e-7, n(a), 1e-6);
  }
  EXPECT_THROW(LevelSet(s.vertices, s.faces, 2e-4, 2e-4), Error);
}

TEST(FemContact, PressedBlockContactForceEqualsBaseReaction) {
  PressedBlock block(0.0);
  block.move_plate({0, 0, -1e-3});
  const Eigen::Vector3d contact = block.total_contact_force();
  const Eigen::Vector3d reaction = block.base_reaction();
  EXPECT_LT(contact.z(), -1.0);  // the plate pushes down, newtons
  EXPECT_LT((contact + reaction).norm(), 1e-6 * contact.norm()) << contact.transpose() << " / " << reaction.transpose();
  // About a 1 mm compression of a 20 mm block (less the barrier gap): E A strain within a factor
  // that allows for the lateral constraint of the fixed base.
  const double uniaxial = 1e6 * kSide * kSide * (1e-3 / kSide);
  EXPECT_GT(-contact.z(), 0.5 * uniaxial);
  EXPECT_LT(-contact.z(), 2.0 * uniaxial);
  // No vertex is inside the plate.
  EXPECT_TRUE(block.sim->barrier().admissible(block.x));
}

TEST(FemContact, FrictionSticksBelowMuAndNeverExceedsIt) {
  const double mu = 0.5;
  PressedBlock block(mu);
  block.move_plate({0, 0, -5e-4});
  const Eigen::Vector3d pressed = block.total_contact_force();
  ASSERT_LT(pressed.z(), -1.0);
  // Friction resists the bulging of the pressed top; on a symmetric block it nearly cancels.
  EXPECT_LT(std::hypot(pressed.x(), pressed.y()), 1e-2 * std::abs(pressed.z()));

  // A small sideways move: the top sticks to the plate and follows it.
  const Eigen::VectorXd before = block.x;
  block.move_plate({5e-5, 0, 0});
  const Eigen::Vector3d stick = block.total_contact_force();
  const double stick_ratio = std::abs(stick.x()) / std::abs(stick.z());
  EXPECT_GT(stick_ratio, 0.01);
  EXPECT_LT(stick_ratio, mu);
  double followed = 0;
  int touching = 0;
  for (Eigen::Index v : face_vertices(block.mesh, faces_with_marker(block.mesh, 6))) {
    followed += block.x(3 * v) - before(3 * v);
    ++touching;
  }
  EXPECT_NEAR(followed / touching, 5e-5, 1e-5);  // within the static-friction threshold

  // A long move: the block slides; the friction force saturates at mu times the normal force.
  block.move_plate({3e-3, 0, 0});
  const Eigen::Vector3d slide = block.total_contact_force();
  const double slide_ratio = std::hypot(slide.x(), slide.y()) / std::abs(slide.z());
  EXPECT_LE(slide_ratio, mu * (1 + 1e-3));
  EXPECT_GT(slide_ratio, 0.9 * mu);
  const Eigen::Vector3d reaction = block.base_reaction();
  EXPECT_LT((slide + reaction).norm(), 1e-6 * slide.norm());
}

TEST(FemContact, ContactPointsShareTheSurfaceAreaOncePerPoint) {
  // A 20 mm cube of 5 mm squares (two right triangles each, longest edge 7.07 mm).
  Surface s = box_surface({0, 0, 0}, {kSide, kSide, kSide}, {4, 4, 4});
  TetgenOptions options;
  options.max_volume = 0.3 * std::pow(kSide / 4, 3);
  const TetMesh mesh = tetrahedralize(s.vertices, s.faces, s.markers, "block", options).mesh;
  const double young = 1e6, dhat = 5e-4, area = 6 * kSide * kSide;
  auto total_area = [&](const std::vector<ContactPoint>& points) {
    double a = 0;
    for (const ContactPoint& p : points) a += p.kappa * dhat / young;
    return a;
  };
  const std::vector<ContactPoint> at_vertices = surface_contact_points(mesh, young, dhat, 0);
  EXPECT_EQ(static_cast<Eigen::Index>(at_vertices.size()), s.vertices.rows());
  EXPECT_NEAR(total_area(at_vertices), area, 1e-12);
  // 1 mm spacing splits each triangle's edges in s = 8: points on shared edges and vertices are
  // counted once, V + E (s - 1) + F (s - 1)(s - 2) / 2 of them.
  const std::vector<ContactPoint> fine = surface_contact_points(mesh, young, dhat, 1e-3);
  const Eigen::Index V = s.vertices.rows(), F = s.faces.rows(), E = 3 * F / 2, k = 8;
  EXPECT_EQ(static_cast<Eigen::Index>(fine.size()), V + E * (k - 1) + F * (k - 1) * (k - 2) / 2);
  EXPECT_NEAR(total_area(fine), area, 1e-12);
  for (const ContactPoint& p : fine) {
    EXPECT_NEAR(p.weight.sum(), 1.0, 1e-15);
    EXPECT_GE(p.weight.minCoeff(), 0.0);
  }
}

TEST(FemContact, PointHessianIsTheDerivativeOfItsForceOnItsTriangle) {
  // One tet whose top face lies 0.25 mm under a plate; one contact point inside that face. The
  // plate is flat, so the Gauss-Newton barrier Hessian is exact: compare with differences of the
  // gradient, blocks between different vertices included.
  Eigen::MatrixX4i tets(1, 4);
  tets << 0, 1, 2, 3;
  Eigen::VectorXd x(12);
  x << 0, 0, 0.01, 0.01, 0, 0.01, 0, 0.01, 0.01, 0, 0, 0;
  Surface p = box_surface({-0.02, -0.02, 0}, {0.02, 0.02, 0.005}, {1, 1, 1});
  const LevelSet plate(p.vertices, p.faces, 2.5e-4, 1e-3);
  RigidPose pose;
  pose.translation = {0.003, 0.003, 0.01 + 2.5e-4};
  ContactPoint point;
  point.vertex = {0, 1, 2};
  point.weight = {0.2, 0.3, 0.5};
  point.kappa = 1e4;
  BarrierContact barrier({point}, 5e-4);
  barrier.set_obstacles({{&plate, pose}});
  SparseSystem system(tets, 4, std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  system.begin(nullptr);
  barrier.add_hessian(x, system);
  const Eigen::MatrixXd lower = Eigen::MatrixXd(system.matrix());
  const Eigen::MatrixXd H = lower + lower.transpose() - Eigen::MatrixXd(lower.diagonal().asDiagonal());
  Eigen::MatrixXd numeric(12, 12);
  for (int d = 0; d < 12; ++d) {
    Eigen::VectorXd plus = x, minus = x, g_plus = Eigen::VectorXd::Zero(12), g_minus = Eigen::VectorXd::Zero(12);
    plus(d) += 1e-8;
    minus(d) -= 1e-8;
    barrier.add_gradient(plus, g_plus);
    barrier.add_gradient(minus, g_minus);
    numeric.col(d) = (g_plus - g_minus) / 2e-8;
  }
  ASSERT_GT(H.norm(), 1.0);
  EXPECT_LT((H - numeric).norm(), 1e-5 * H.norm()) << H << "\n\n" << numeric;
  EXPECT_GT(std::abs(H(2, 5)), 0.1 * std::abs(H(2, 2)));  // vertex 0 z against vertex 1 z
}

TEST(FemContact, ABarBetweenVerticesIsFeltOnlyByPointsOnTheFaces) {
  // A 2 mm wide bar pressed 0.3 mm into the top face along a line 2.5 mm from the nearest
  // vertices (5 mm grid): no vertex comes within the barrier's reach, so vertex contact lets the
  // bar through; the contact points between the vertices stop it.
  const double x_between = 7.5e-3;
  PressedBlock vertices_only(0.0, 4, 1e-4, 0.0, 2e-3, x_between), sampled(0.0, 4, 1e-4, 1e-3, 2e-3, x_between);
  vertices_only.move_plate({0, 0, -3e-4 - 0.8 * 5e-4});
  sampled.move_plate({0, 0, -3e-4 - 0.8 * 5e-4});
  EXPECT_EQ(vertices_only.total_contact_force().norm(), 0.0);
  const Eigen::Vector3d pressed = sampled.total_contact_force();
  EXPECT_LT(pressed.z(), -0.1);  // newtons
  EXPECT_LT((pressed + sampled.base_reaction()).norm(), 1e-6 * pressed.norm());
  // The force goes to the vertices of the faces under the bar (and of the side faces it crosses
  // at the top edge), by their weights: all on the grid lines either side of the bar.
  const Eigen::VectorXd f = sampled.sim->contact_forces(sampled.x);
  int loaded = 0;
  for (Eigen::Index v = 0; v < sampled.body->vertex_count(); ++v)
    if (f.segment<3>(3 * v).norm() > 1e-3) {
      ++loaded;
      EXPECT_NEAR(sampled.mesh.vertices(v, 0), x_between, 2.5e-3 + 1e-12);
    }
  EXPECT_GE(loaded, 10);  // two rows of five vertices either side of the bar
}

TEST(FemContact, CoulombExcessSumsTheFrictionBeyondMuTimesTheNormalForce) {
  // Two vertices with normals up: one within its bound, one 1 N beyond it.
  Eigen::VectorXd friction(6), normal(2), normals = Eigen::VectorXd::Zero(6);
  friction << 0.3, 0.4, 0.0, 3.0, 0.0, 0.7;  // the second's normal part (0.7 N) is not friction
  normal << 2.0, 4.0;
  normals(2) = normals(5) = 1;
  EXPECT_NEAR(coulomb_excess(friction, normal, normals, 0.5), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(coulomb_excess(friction, normal, normals, 1.0), 0.0);
  EXPECT_EQ(coulomb_excess(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(2), normals, 0.5), 0.0);
}

TEST(FemContact, LaggedFrictionIsReSolvedUntilTheCoulombBoundHolds) {
  const double mu = 0.5, tolerance = 1e-3;
  PressedBlock iterated(mu, 30, tolerance), once(mu, 1, tolerance);
  for (PressedBlock* block : {&iterated, &once}) block->move_plate({0, 0, -5e-4});
  const StepStats slid = iterated.move_plate({3e-3, 0, 0});
  once.move_plate({3e-3, 0, 0});
  // Iterated, the excess left is within the tolerance and it took more than one solve a substep.
  EXPECT_EQ(slid.unconverged_friction, 0);
  EXPECT_GT(slid.lagged_solves, slid.substeps);
  EXPECT_LE(slid.coulomb_excess, tolerance);
  EXPECT_LE(iterated.sim->coulomb_excess_at(iterated.x), tolerance);
  // One solve with the normal forces of before the move leaves more.
  EXPECT_GT(once.sim->coulomb_excess_at(once.x), iterated.sim->coulomb_excess_at(iterated.x));
}

}  // namespace
}  // namespace pipeline::fem
