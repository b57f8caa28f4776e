// fem.solve: one quasi-static Neo-Hookean load case.
#pragma once

#include <pipe/sdk.h>
#include <pipe/vocab/tet_mesh.h>

#include <vector>

namespace pipeline::fem {

struct SolveStage : Stage {
  SolveStage()
      : Stage("fem.solve",
              "Solves one quasi-static load case of a compressible Neo-Hookean solid (mirroring paper, eq. 9-10) on a "
              "tetrahedral mesh: Newton's method with analytic element Hessians (projected to positive "
              "semi-definite where the exact one is indefinite), CHOLMOD's sparse Cholesky (reused to precondition "
              "conjugate gradients on later steps while it still does so well), and a line search "
              "that never inverts an element. Boundary regions are chosen by face marker or plane and get a "
              "prescribed displacement or a dead traction (see 'boundary'); gravity acts on the mass. Fails with "
              "the residual history if Newton does not converge within max_iterations.") {}
  Input<TetMesh> mesh = input<TetMesh>("mesh", "The body, rest configuration, metres.");
  Output<Matrix> displacement = output<Matrix>("displacement", "Vertex displacements (vertices x 3), m.");
  Output<Table> reactions = output<Table>(
      "reactions", "Per boundary region: force the support exerts on the body (fx, fy, fz, N) and its vertex count.");
  Output<Json> stats = output<Json>("stats", "Newton iterations, residual history, timings.");
  Param<double> young_modulus = param("young_modulus", 1e6, "Young's modulus E.").min(0).unit("Pa");
  Param<double> poisson_ratio = param("poisson_ratio", 0.35, "Poisson's ratio nu.").range(-0.999, 0.499);
  Param<double> density = param("density", 0.0, "Mass density, for gravity.").min(0).unit("kg/m^3");
  Param<std::vector<double>> gravity = param("gravity", std::vector<double>{0, 0, -9.81}, "Gravity vector.").unit("m/s^2");
  Param<nlohmann::json> boundary = param(
      "boundary", nlohmann::json::object(),
      "Regions {name: {plane: [nx, ny, nz, offset] | marker: m, tolerance: m, displacement: [ux|null, uy|null, uz|null] "
      "| traction: [tx, ty, tz]}}: displacements in m (null leaves an axis free), tractions in Pa per reference area.");
  Param<double> relative_tolerance =
      param("relative_tolerance", 1e-9, "Newton stops when |residual| <= this times the force scale.").range(1e-15, 1e-2);
  Param<int> max_iterations = param("max_iterations", 50, "Newton iteration cap.").range(1, 1000);
  Param<int> krylov_iterations = param("krylov_iterations", 20,
                                       "Conjugate-gradient iterations a Newton step may take, preconditioned by the last "
                                       "factorisation, before it factorises its own matrix (0: factorise every step).")
                                     .range(0, 1000);
  void run(Context& ctx) const override;
};

}  // namespace pipeline::fem
