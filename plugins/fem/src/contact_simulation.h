// Quasi-static marching of a body against rigid level-set obstacles that move along prescribed
// rigid motions: each step interpolates the obstacles' poses, advances them as far as keeps every
// surface vertex outside them, and solves the frictional equilibrium there (barrier contact,
// lagged friction re-solved with updated normal forces).
#pragma once

#include "contact.h"
#include "static_solver.h"

#include <pipe/vocab/tet_mesh.h>

#include <memory>
#include <vector>

namespace pipeline::fem {

struct ContactOptions {
  double dhat = 5e-4;              // m, contact distance of the barrier
  double friction = 0.5;           // Coulomb coefficient mu
  double slip_threshold = 1e-5;    // m, tangential slip below which friction is static (IPC eps)
  int lagged_updates = 2;          // solves per step with re-lagged normal forces
  int max_substeps = 64;           // cap on obstacle advances per step
  NewtonOptions newton;
};

struct StepStats {
  int substeps = 0;
  int newton_iterations = 0;
  double residual = 0, force_scale = 0;
};

class ContactSimulation {
 public:
  // Contact acts on the boundary vertices of `mesh`; `solver` holds the elastic body, loads and
  // prescribed dofs. Obstacles keep their level sets (not owned) and start at `poses`.
  ContactSimulation(const TetMesh& mesh, StaticSolver& solver, std::vector<const LevelSet*> obstacles,
                    std::vector<RigidPose> poses, const ContactOptions& options);

  // Moves the obstacles to `target` poses, marching x to equilibrium.
  StepStats step(Eigen::VectorXd& x, const std::vector<RigidPose>& target);
  // Solves at the current poses (e.g. the initial state, or after changing prescribed dofs).
  StepStats settle(Eigen::VectorXd& x);

  const std::vector<RigidPose>& poses() const { return poses_; }
  // Force the obstacles exert on each vertex (normal barrier plus friction), 3 per vertex.
  Eigen::VectorXd contact_forces(const Eigen::VectorXd& x) const;
  const BarrierContact& barrier() const { return *barrier_; }

 private:
  std::vector<Obstacle> obstacles_at(const std::vector<RigidPose>& poses) const;
  void lag_friction(const Eigen::VectorXd& x, const std::vector<RigidPose>& from, const std::vector<RigidPose>& to);
  void solve_lagged(Eigen::VectorXd& x, const std::vector<RigidPose>& from, StepStats& stats);

  StaticSolver& solver_;
  std::vector<const LevelSet*> level_sets_;
  std::vector<RigidPose> poses_;
  ContactOptions options_;
  std::unique_ptr<BarrierContact> barrier_;
  std::unique_ptr<LaggedFriction> friction_;
};

// Interpolates between two poses: translation linearly, rotation by slerp.
RigidPose interpolate(const RigidPose& a, const RigidPose& b, double s);

}  // namespace pipeline::fem
