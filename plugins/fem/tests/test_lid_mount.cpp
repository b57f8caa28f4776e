// The lid on its lock mechanism (lid_mount.h): pressed, it gives on the spring, k x travel; past
// lid_travel it bottoms out; pulled, the thread's lugs hold it; turned, the thread resists with
// its torque and the neck keeps it on its axis. The top face is moved by prescribed
// displacements here (no contact), so the reaction there is the mount's through the lid.
#include <gtest/gtest.h>

#include "boundary.h"
#include "lid_mount.h"
#include "shapes.h"
#include "static_solver.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace pipeline::fem {
namespace {

constexpr double kRadius = 0.015, kHeight = 0.02, kYoung = 2e7, kDhat = 5e-4;
// The mirroring bottles' values (BottleSpec's lid_stiffness and lid_travel, baxter's thread_torque).
const LidMechanism kMechanism{2000, 0.003, 1.5};

struct Lid {
  TetMesh mesh;
  std::vector<Eigen::Index> top, base_faces;
  Lid() {
    Surface s = cylinder_surface(kRadius, kHeight, 24, 4, 3);
    TetgenOptions options;
    options.max_volume = 1e-7;
    mesh = tetrahedralize(s.vertices, s.faces, s.markers, "lid", options).mesh;
    top = face_vertices(mesh, faces_with_marker(mesh, 3));
    base_faces = faces_with_marker(mesh, 2);
  }
};

const Lid& lid() {
  static const Lid l;
  return l;
}

LidMount make_mount(const LidMechanism& m = kMechanism) {
  LidMountOptions o;
  o.stop_stiffness = kYoung / kDhat;
  o.slip_threshold = 1e-5;
  return LidMount(lid().mesh, lid().base_faces, Eigen::Vector2d::Zero(), m, o);
}

Eigen::VectorXd rest(const TetMesh& m) {
  Eigen::VectorXd x(3 * m.vertices.rows());
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) x.segment<3>(3 * v) = m.vertices.row(v).transpose();
  return x;
}

// Moves the top face rigidly (turned by `angle` about the axis, then by `shift`), solves, and
// returns the state; `top_force` gets the total force the top's supports exert on the lid.
Eigen::VectorXd press_top(const LidMount& mount, const Eigen::Vector3d& shift, double angle, Eigen::Vector3d* top_force,
                          double* top_torque = nullptr) {
  const TetMesh& m = lid().mesh;
  const ElasticBody body(m, NeoHookean::from_young_poisson(kYoung, 0.4));
  StaticSolver solver(body);
  solver.set_external_force(Eigen::VectorXd::Zero(3 * m.vertices.rows()));
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Index v : lid().top) {
    const Eigen::Vector3d p = turn * m.vertices.row(v).transpose() + shift;
    for (int a = 0; a < 3; ++a) solver.prescribe(3 * v + a, p(a));
  }
  solver.set_potentials({&mount});
  Eigen::VectorXd x = rest(m);
  NewtonOptions newton;
  newton.relative_tolerance = 1e-10;
  solver.solve(x, newton);
  // On a prescribed dof the gradient is the force the support exerts on the body.
  const Eigen::VectorXd g = solver.gradient(x);
  *top_force = Eigen::Vector3d::Zero();
  double torque = 0;
  for (Eigen::Index v : lid().top) {
    const Eigen::Vector3d f = g.segment<3>(3 * v);
    *top_force += f;
    torque += x(3 * v) * f.y() - x(3 * v + 1) * f.x();
  }
  if (top_torque) *top_torque = torque;
  return x;
}

TEST(FemLidMount, APressGivesOnTheSpringWithStiffnessTimesTravel) {
  const LidMount mount = make_mount();
  for (double press : {0.001, 0.0025}) {
    Eigen::Vector3d top;
    const Eigen::VectorXd x = press_top(mount, {0, 0, -press}, 0, &top);
    const LidMount::Reaction r = mount.reaction(x);
    // The lid is some 700 times stiffer axially (E A / h) than its spring: it moves nearly whole.
    EXPECT_NEAR(r.drop, press, 0.01 * press) << press;
    EXPECT_NEAR(r.force.z(), kMechanism.stiffness * r.drop, 1e-3 * kMechanism.stiffness * r.drop) << press;
    EXPECT_NEAR(-top.z(), kMechanism.stiffness * press, 0.01 * kMechanism.stiffness * press) << press;
    EXPECT_NEAR(r.force.z(), -top.z(), 1e-6 * std::abs(top.z())) << press;
  }
}

TEST(FemLidMount, APressBeyondTheTravelBottomsOut) {
  const LidMount mount = make_mount();
  const double travel = kMechanism.travel, beyond = travel + 0.0003;
  Eigen::Vector3d top;
  const Eigen::VectorXd x = press_top(mount, {0, 0, -beyond}, 0, &top);
  const LidMount::Reaction r = mount.reaction(x);
  // The base stops at the travel (the bottle's stop, some 40 times stiffer than this lid, gives a
  // few micrometres), and the rest of the press compresses the lid itself: far more than the
  // spring's k x travel.
  EXPECT_GT(r.drop, travel);
  EXPECT_LT(r.drop, travel + 0.05 * (beyond - travel));
  const double column = kYoung * M_PI * kRadius * kRadius / kHeight;  // E A / h of the lid, about 7e5 N/m
  EXPECT_GT(-top.z(), kMechanism.stiffness * travel + 0.5 * column * (beyond - travel));
  EXPECT_NEAR(r.force.z(), -top.z(), 1e-6 * std::abs(top.z()));
}

TEST(FemLidMount, APullMeetsTheThreadsLugs) {
  const LidMount mount = make_mount();
  Eigen::Vector3d top;
  const Eigen::VectorXd x = press_top(mount, {0, 0, 0.0002}, 0, &top);
  const LidMount::Reaction r = mount.reaction(x);
  // Held at its rest height, the lid is stretched: the reaction is the lid's, not a spring's.
  EXPECT_LT(-r.drop, 0.05 * 0.0002);
  EXPECT_LT(r.force.z(), -0.5 * 0.0002 * kYoung * M_PI * kRadius * kRadius / kHeight);
}

TEST(FemLidMount, ATwistTurnsTheLidAgainstTheThreadTorqueOnItsAxis) {
  const LidMount mount = make_mount();
  const double angle = 0.1;
  Eigen::Vector3d top;
  double torque = 0;
  const Eigen::VectorXd x = press_top(mount, Eigen::Vector3d::Zero(), angle, &top, &torque);
  const LidMount::Reaction r = mount.reaction(x);
  // Turned 0.1 rad (1.5 mm at the rim, far past the thread's 10 um of static slip), the base
  // slides: the thread resists with its torque, and the top's supports carry it.
  EXPECT_NEAR(r.torque, -kMechanism.thread_torque, 0.01 * kMechanism.thread_torque);
  EXPECT_NEAR(torque, kMechanism.thread_torque, 0.01 * kMechanism.thread_torque);
  EXPECT_LT(top.head<2>().norm(), 0.01 * kMechanism.thread_torque / kRadius);
  // The neck keeps the base on its axis: every base vertex at its radius within 20 um, while the
  // rim slid 1.5 mm (what is left is the lid's own finite torsion, some 0.05 rad over its
  // height at this torque, which moves points radially by about r phi^2 / 2).
  for (Eigen::Index f : lid().base_faces)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index v = lid().mesh.boundary_faces(f, k);
      EXPECT_NEAR(x.segment<2>(3 * v).norm(), lid().mesh.vertices.row(v).head<2>().norm(), 2e-5) << v;
    }
  // Half the torque for half the thread's: the resistance is the thread's, not the lid's.
  LidMechanism loose = kMechanism;
  loose.thread_torque /= 2;
  const LidMount half = make_mount(loose);
  double loose_torque = 0;
  press_top(half, Eigen::Vector3d::Zero(), angle, &top, &loose_torque);
  EXPECT_NEAR(loose_torque, kMechanism.thread_torque / 2, 0.01 * kMechanism.thread_torque);
}

TEST(FemLidMount, ForcesAreTheEnergysGradient) {
  const LidMount mount = make_mount();
  const TetMesh& m = lid().mesh;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 2e-6);
  // A turned and pressed state past the travel, base vertices in every regime.
  Eigen::VectorXd x = rest(m);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    x.segment<3>(3 * v) = turn * x.segment<3>(3 * v) + Eigen::Vector3d(0, 0, -0.003 * (v % 3));
    for (int a = 0; a < 3; ++a) x(3 * v + a) += noise(rng);
  }
  Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
  mount.add_gradient(x, g);
  // Central differences are exact on the quadratic terms; what is left is round-off of the
  // energy's stiff stop terms, about 1e-16 |E| / h.
  const double h = 1e-8, round_off = 1e-14 * std::abs(mount.energy(x)) / h;
  int checked = 0;
  for (Eigen::Index d = 0; d < x.size(); d += 7) {
    if (g(d) == 0) continue;
    Eigen::VectorXd a = x, b = x;
    a(d) += h;
    b(d) -= h;
    EXPECT_NEAR((mount.energy(a) - mount.energy(b)) / (2 * h), g(d), 1e-5 * std::abs(g(d)) + round_off) << d;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(FemLidMount, BadMechanismValuesAreErrorsNamingThem) {
  for (auto [m, name] : {std::pair{LidMechanism{0, 0.003, 1.5}, "lid_stiffness"},
                         std::pair{LidMechanism{2000, 0, 1.5}, "lid_travel"},
                         std::pair{LidMechanism{2000, 0.003, -1}, "thread_torque"}}) {
    try {
      make_mount(m);
      ADD_FAILURE() << name << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace pipeline::fem
