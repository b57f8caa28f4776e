// Verification of the Neo-Hookean solver against exact and closed-form answers.
#include <gtest/gtest.h>

#include "boundary.h"
#include "elastic_body.h"
#include "linear_solver.h"
#include "shapes.h"
#include "static_solver.h"
#include "tetgen_mesher.h"

#include <pipe/error.h>

#include <Eigen/Dense>

#include <cmath>

namespace pipeline::fem {
namespace {

// A box meshed with TetGen, its surface kept (-Y), tets no larger than about the surface spacing.
TetMesh box_mesh(const Eigen::Vector3d& hi, const Eigen::Vector3i& divisions) {
  Surface s = box_surface(Eigen::Vector3d::Zero(), hi, divisions);
  TetgenOptions options;
  options.max_volume = 0.3 * std::pow(hi.cwiseQuotient(divisions.cast<double>()).minCoeff(), 3);
  return tetrahedralize(s.vertices, s.faces, s.markers, "box", options).mesh;
}

Eigen::VectorXd positions(const TetMesh& m) {
  Eigen::VectorXd x(3 * m.vertices.rows());
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) x.segment<3>(3 * v) = m.vertices.row(v).transpose();
  return x;
}

// Prescribes the displacement along `axis` of the vertices of the faces with `marker`.
// Box markers: 1 x=0, 2 x=hi, 3 y=0, 4 y=hi, 5 z=0, 6 z=hi.
void roller(StaticSolver& solver, const TetMesh& m, int marker, int axis, double displacement) {
  for (Eigen::Index v : face_vertices(m, faces_with_marker(m, marker)))
    solver.prescribe(3 * v + axis, m.vertices(v, axis) + displacement);
}

double reaction(const StaticSolver& solver, const TetMesh& m, const Eigen::VectorXd& x, int marker, int axis) {
  const Eigen::VectorXd g = solver.gradient(x);
  double sum = 0;
  for (Eigen::Index v : face_vertices(m, faces_with_marker(m, marker))) sum += g(3 * v + axis);
  return sum;
}

// Lateral stretch a of uniaxial stress with axial stretch s: mu (a - 1/a) + lambda log(a^2 s) / a = 0.
double lateral_stretch(const NeoHookean& mat, double s) {
  double a = 1;
  for (int i = 0; i < 50; ++i) {
    const double f = mat.mu * (a - 1 / a) + mat.lambda * std::log(a * a * s) / a;
    const double df = mat.mu * (1 + 1 / (a * a)) + mat.lambda * (2 - std::log(a * a * s)) / (a * a);
    a -= f / df;
  }
  return a;
}

TEST(FemMaterial, StressIsTheEnergyGradientAndTheTangentItsDerivative) {
  NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.35);
  Eigen::Matrix3d F;
  F << 1.1, 0.2, -0.05, 0.03, 0.9, 0.1, -0.1, 0.05, 1.2;
  const Eigen::Matrix3d P = mat.first_piola(F);
  const Matrix9d H = mat.stress_derivative(F);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      Eigen::Matrix3d Fp = F, Fm = F;
      Fp(i, j) += h;
      Fm(i, j) -= h;
      EXPECT_NEAR((mat.energy_density(Fp) - mat.energy_density(Fm)) / (2 * h), P(i, j), 1e-6 * mat.mu);
      const Eigen::Matrix3d dP = (mat.first_piola(Fp) - mat.first_piola(Fm)) / (2 * h);
      for (int l = 0; l < 3; ++l)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(H(k + 3 * l, i + 3 * j), dP(k, l), 1e-5 * mat.mu);
    }
  Eigen::Matrix3d inverted = F;
  inverted.col(0) *= -1;
  EXPECT_TRUE(std::isinf(mat.energy_density(inverted)));
}

TEST(FemMaterial, ProjectionMakesTheTangentPositiveSemiDefinite) {
  NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.3);
  Eigen::Matrix3d F = Eigen::Vector3d(0.3, 1.8, 1.0).asDiagonal();  // strong compression: indefinite
  Matrix9d H = mat.stress_derivative(F);
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Matrix9d>(H).eigenvalues().minCoeff(), 0);
  Matrix9d projected = H;
  project_to_psd(projected);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix9d>(projected).eigenvalues().minCoeff(), -1e-9 * mat.mu);
  Matrix9d at_rest = mat.stress_derivative(Eigen::Matrix3d::Identity());
  Matrix9d copy = at_rest;
  project_to_psd(copy);
  EXPECT_EQ(copy, at_rest);  // positive definite tangents are left alone
}

TEST(FemMaterial, BadParametersAreErrors) {
  EXPECT_THROW(NeoHookean::from_young_poisson(-1, 0.3), Error);
  EXPECT_THROW(NeoHookean::from_young_poisson(1e6, 0.5), Error);
  EXPECT_THROW(NeoHookean::from_lame(0, 1), Error);
  EXPECT_THROW(NeoHookean::from_lame(1, -1), Error);
}

TEST(FemMechanics, PatchTestReproducesAnAffineDeformationExactly) {
  TetMesh m = box_mesh({1, 1, 1}, {3, 3, 3});
  ElasticBody body(m, NeoHookean::from_young_poisson(1e6, 0.35));
  StaticSolver solver(body);
  Eigen::Matrix3d A;
  A << 1.2, 0.1, 0.0, -0.05, 0.9, 0.15, 0.02, 0.0, 1.1;
  const Eigen::Vector3d b(0.3, -0.2, 0.1);
  for (Eigen::Index v : face_vertices(m, std::vector<Eigen::Index>([&] {
         std::vector<Eigen::Index> all(static_cast<size_t>(m.boundary_faces.rows()));
         for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<Eigen::Index>(f);
         return all;
       }())))
    for (int axis = 0; axis < 3; ++axis)
      solver.prescribe(3 * v + axis, (A * m.vertices.row(v).transpose() + b)(axis));
  Eigen::VectorXd x = positions(m);
  NewtonReport report = solver.solve(x, {});
  ASSERT_GT(m.vertices.rows(), m.surface_vertex_count);  // there are interior vertices to test
  double worst = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    worst = std::max(worst, (x.segment<3>(3 * v) - (A * m.vertices.row(v).transpose() + b)).norm());
  EXPECT_LT(worst, 1e-10);
  for (Eigen::Index t = 0; t < body.tet_count(); ++t) ASSERT_LT((body.deformation_gradient(x, t) - A).norm(), 1e-9);
  EXPECT_LE(report.newton_steps(), 8);
}

TEST(FemMechanics, UniaxialStretchMatchesClosedForm) {
  const NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.35);
  TetMesh m = box_mesh({1, 1, 1}, {3, 3, 3});
  ElasticBody body(m, mat);
  StaticSolver solver(body);
  const double s = 1.3;
  roller(solver, m, 1, 0, 0.0);
  roller(solver, m, 3, 1, 0.0);
  roller(solver, m, 5, 2, 0.0);
  roller(solver, m, 6, 2, s - 1);
  Eigen::VectorXd x = positions(m);
  NewtonReport report = solver.solve(x, {});
  const double a = lateral_stretch(mat, s);
  const double J = a * a * s;
  const double P33 = mat.mu * (s - 1 / s) + mat.lambda * std::log(J) / s;
  const double force = reaction(solver, m, x, 6, 2);  // the support pulls the top face up: +z
  EXPECT_NEAR(force / P33, 1.0, 0.01);
  EXPECT_NEAR(force / P33, 1.0, 1e-6);  // linear tets represent this homogeneous state exactly
  double worst = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    worst = std::max(worst, std::abs(x(3 * v) - a * m.vertices(v, 0)));
    worst = std::max(worst, std::abs(x(3 * v + 1) - a * m.vertices(v, 1)));
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LE(report.newton_steps(), 12);
}

TEST(FemMechanics, HydrostaticCompressionUnderDeadPressureMatchesClosedForm) {
  const NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.3);
  TetMesh m = box_mesh({1, 1, 1}, {3, 3, 3});
  ElasticBody body(m, mat);
  StaticSolver solver(body);
  roller(solver, m, 1, 0, 0.0);
  roller(solver, m, 3, 1, 0.0);
  roller(solver, m, 5, 2, 0.0);
  const double p = 2e5;  // nominal pressure, Pa
  Eigen::VectorXd f = traction_load(m, faces_with_marker(m, 2), {-p, 0, 0}) +
                      traction_load(m, faces_with_marker(m, 4), {0, -p, 0}) +
                      traction_load(m, faces_with_marker(m, 6), {0, 0, -p});
  solver.set_external_force(f);
  Eigen::VectorXd x = positions(m);
  NewtonReport report = solver.solve(x, {});
  // Stretch s of F = s I under nominal pressure p: mu (s - 1/s) + 3 lambda log(s) / s = -p.
  double s = 1;
  for (int i = 0; i < 50; ++i) {
    const double r = mat.mu * (s - 1 / s) + 3 * mat.lambda * std::log(s) / s + p;
    const double dr = mat.mu * (1 + 1 / (s * s)) + 3 * mat.lambda * (1 - std::log(s)) / (s * s);
    s -= r / dr;
  }
  ASSERT_LT(s, 0.95);  // a real compression
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    for (int axis = 0; axis < 3; ++axis) ASSERT_NEAR(x(3 * v + axis), s * m.vertices(v, axis), 0.01 * s);
  for (Eigen::Index t = 0; t < body.tet_count(); ++t)
    ASSERT_LT((body.deformation_gradient(x, t) - s * Eigen::Matrix3d::Identity()).norm(), 1e-6);
  EXPECT_LE(report.newton_steps(), 12);
}

TEST(FemMechanics, NewtonConvergesQuadratically) {
  const NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.35);
  TetMesh m = box_mesh({0.02, 0.02, 0.06}, {2, 2, 6});
  ElasticBody body(m, mat);
  StaticSolver solver(body);
  roller(solver, m, 5, 0, 0.0);
  roller(solver, m, 5, 1, 0.0);
  roller(solver, m, 5, 2, 0.0);
  // A pulling and shearing dead load on the top face: an inhomogeneous state, 10-20% strains.
  solver.set_external_force(traction_load(m, faces_with_marker(m, 6), {1.5e4, 1e4, 6e4}));
  Eigen::VectorXd x = positions(m);
  NewtonOptions options;
  options.relative_tolerance = 1e-13;
  NewtonReport report = solver.solve(x, options);
  std::vector<double> r;
  for (const auto& it : report.iterations) r.push_back(it.residual / it.force_scale);
  ASSERT_GE(r.size(), 4u) << report.history();
  // Near the solution each full step squares the residual: r_k+1 <= C r_k^2 with a moderate C
  // (a linearly converging method would give r_k+1 ~ c r_k, i.e. C ~ 1 / r_k, above 1e4 here).
  int checked = 0;
  for (size_t k = 0; k + 1 < r.size(); ++k) {
    if (r[k] > 1e-2 || r[k + 1] < 1e-12 || report.iterations[k].step != 1) continue;
    EXPECT_LT(r[k + 1], 100 * r[k] * r[k]) << report.history() << " at " << k;
    ++checked;
  }
  EXPECT_GE(checked, 1) << report.history();
}

// Conjugate gradients preconditioned by a factorisation of a nearby matrix: a few iterations
// give the direct solution of the new matrix; an indefinite matrix or no factorisation is a
// refusal, not a wrong answer.
TEST(FemLinearSolver, ConjugateGradientsPreconditionedByANearbyFactorSolveTheNewMatrix) {
  const int n = 200;
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 4.0 + 0.01 * i);
    if (i > 0) entries.emplace_back(i, i - 1, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n), b(n, n), indefinite(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  for (auto& e : entries) e = Eigen::Triplet<double>(e.row(), e.col(), e.row() == e.col() ? 1.1 * e.value() : e.value());
  b.setFromTriplets(entries.begin(), entries.end());
  for (auto& e : entries) e = Eigen::Triplet<double>(e.row(), e.col(), e.row() == e.col() ? (e.row() == 7 ? -5.0 : e.value()) : e.value());
  indefinite.setFromTriplets(entries.begin(), entries.end());
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n, -1, 2);

  LinearSolver solver;
  Eigen::VectorXd x;
  int iterations = -1;
  EXPECT_FALSE(solver.preconditioned_cg(b, rhs, 1e-10, 50, x, iterations)) << "no factorisation to precondition with";
  solver.factorize(a);
  ASSERT_TRUE(solver.preconditioned_cg(b, rhs, 1e-10, 50, x, iterations));
  EXPECT_GT(iterations, 1);
  EXPECT_LE(iterations, 12);  // the preconditioned matrix's eigenvalues lie in [1, 1.1]
  const Eigen::VectorXd residual = b.selfadjointView<Eigen::Lower>() * x - rhs;
  EXPECT_LE(residual.norm(), 1e-10 * rhs.norm());
  EXPECT_FALSE(solver.preconditioned_cg(b, rhs, 1e-10, 2, x, iterations)) << "2 iterations cannot reach 1e-10";
  EXPECT_EQ(iterations, 2);
  EXPECT_FALSE(solver.preconditioned_cg(indefinite, rhs, 1e-10, 50, x, iterations)) << "negative curvature";
}

// Newton with the last factorisation reused through conjugate gradients reaches the same
// equilibrium as Newton that factorises every step, factorising less.
TEST(FemMechanics, ReusingTheFactorisationReachesTheSameEquilibriumWithFewerFactorisations) {
  const NeoHookean mat = NeoHookean::from_young_poisson(1e6, 0.35);
  TetMesh m = box_mesh({0.02, 0.02, 0.06}, {3, 3, 9});
  ElasticBody body(m, mat);
  auto solve = [&](int krylov_iterations, NewtonReport& report) {
    StaticSolver solver(body);
    for (int axis = 0; axis < 3; ++axis) roller(solver, m, 5, axis, 0.0);
    roller(solver, m, 6, 0, 0.0);
    roller(solver, m, 6, 1, 0.0);
    roller(solver, m, 6, 2, -0.006);
    Eigen::VectorXd x = positions(m);
    NewtonOptions options;
    options.relative_tolerance = 1e-10;
    options.krylov_iterations = krylov_iterations;
    report = solver.solve(x, options);
    return std::make_pair(x, reaction(solver, m, x, 6, 2));
  };
  auto factorisations = [](const NewtonReport& r) {
    int n = 0;
    for (const auto& it : r.iterations) n += it.factorised;
    return n;
  };
  NewtonReport direct, reused;
  const auto [x_direct, f_direct] = solve(0, direct);
  const auto [x_reused, f_reused] = solve(20, reused);
  EXPECT_EQ(factorisations(direct), direct.newton_steps()) << direct.history();
  EXPECT_LT(factorisations(reused), factorisations(direct)) << reused.history();
  EXPECT_NEAR(f_reused, f_direct, 1e-9 * std::abs(f_direct));
  EXPECT_LE((x_reused - x_direct).cwiseAbs().maxCoeff(), 1e-9 * 0.06);
  EXPECT_LE(reused.residual, 1e-10 * reused.force_scale);
}

TEST(FemMechanics, CantileverTipDeflectionConvergesUnderRefinement) {
  // A 100 x 10 x 10 mm beam clamped at x = 0 under a small tip shear load: linear tets are stiff
  // (shear locking) on coarse meshes and converge towards Timoshenko beam theory as they refine.
  const double L = 0.1, h = 0.01, E = 1e6, nu = 0.3, P = 0.01;
  const NeoHookean mat = NeoHookean::from_young_poisson(E, nu);
  std::vector<double> deflections;
  for (int level = 0; level < 3; ++level) {
    const int n = 1 << level;  // 1, 2, 4 divisions across
    TetMesh m = box_mesh({L, h, h}, {10 * n, n, n});
    ElasticBody body(m, mat);
    StaticSolver solver(body);
    for (int axis = 0; axis < 3; ++axis) roller(solver, m, 1, axis, 0.0);
    const auto tip = faces_with_marker(m, 2);
    solver.set_external_force(traction_load(m, tip, {0, 0, -P / (h * h)}));
    Eigen::VectorXd x = positions(m);
    solver.solve(x, {});
    double sum = 0;
    const auto tip_vertices = face_vertices(m, tip);
    for (Eigen::Index v : tip_vertices) sum += m.vertices(v, 2) - x(3 * v + 2);
    deflections.push_back(sum / static_cast<double>(tip_vertices.size()));
  }
  const double I = h * h * h * h / 12, G = E / (2 * (1 + nu));
  const double timoshenko = P * L * L * L / (3 * E * I) + P * L / (5.0 / 6.0 * G * h * h);
  ASSERT_LT(deflections[2] / L, 0.05);  // small enough for beam theory
  std::vector<double> error;
  for (double d : deflections) error.push_back(timoshenko - d);
  const std::string all = ::testing::PrintToString(deflections) + " vs " + std::to_string(timoshenko);
  EXPECT_GT(error[2], 0) << all;  // stiff from above, as displacement elements are
  EXPECT_LT(error[1], 0.7 * error[0]) << all;
  EXPECT_LT(error[2], 0.7 * error[1]) << all;
  EXPECT_LT(error[2] / error[1], error[1] / error[0]) << all;  // the rate improves towards O(h^2)
  EXPECT_LT(error[2] / timoshenko, 0.2) << all;
}

TEST(FemMechanics, NonConvergenceIsAnErrorWithResidualHistory) {
  TetMesh m = box_mesh({1, 1, 1}, {2, 2, 2});
  ElasticBody body(m, NeoHookean::from_young_poisson(1e6, 0.3));
  StaticSolver solver(body);
  roller(solver, m, 5, 2, 0.0);
  roller(solver, m, 5, 0, 0.0);
  roller(solver, m, 5, 1, 0.0);
  solver.set_external_force(traction_load(m, faces_with_marker(m, 6), {3e5, 0, -3e5}));
  Eigen::VectorXd x = positions(m);
  NewtonOptions options;
  options.max_iterations = 2;
  try {
    solver.solve(x, options);
    FAIL() << "expected a non-convergence error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge in 2 iterations"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("history: "), std::string::npos) << e.what();
  }
}

TEST(FemMechanics, InvertedStartIsAnError) {
  TetMesh m = box_mesh({1, 1, 1}, {2, 2, 2});
  ElasticBody body(m, NeoHookean::from_young_poisson(1e6, 0.3));
  StaticSolver solver(body);
  Eigen::VectorXd x = positions(m);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) x(3 * v) *= -1;  // mirror: every tet inverted
  EXPECT_THROW(solver.solve(x, {}), Error);
}

}  // namespace
}  // namespace pipeline::fem
