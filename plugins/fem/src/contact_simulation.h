// Quasi-static marching of a body against rigid level-set obstacles that move along prescribed
// rigid motions: each step interpolates the obstacles' poses, advances them as far as keeps every
// contact point of the surface outside them, and solves the frictional equilibrium there (barrier contact,
// lagged friction re-solved with updated normal forces until the Coulomb bound holds).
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
  // m, largest distance between contact points on a surface triangle (contact_points.h); 0: at
  // the vertices only. 1 mm: twice dhat, so a pad's edge, which the barrier feels over dhat, always
  // has a point within its reach, and a 22 mm pad meets some twenty rows of points, not the four
  // or five vertices under it.
  double contact_spacing = 1e-3;
  // Lagged friction is re-solved with the normal forces of the last solution until the tangential
  // forces exceed mu times those normal forces by at most this fraction of the friction capacity,
  // sum_q max(0, |f_t,q| - mu lambda_q) <= tolerance * mu * sum_q lambda_q (per contact point q), or the cap is reached.
  double coulomb_tolerance = 0.01;
  int max_lagged_updates = 20;     // solves per step at most
  int max_substeps = 64;           // cap on obstacle advances per step
  NewtonOptions newton;
};

struct StepStats {
  int substeps = 0;
  int newton_iterations = 0;
  double residual = 0, force_scale = 0;
  int lagged_solves = 0;        // over all substeps
  int unconverged_friction = 0;  // substeps that hit max_lagged_updates
  double coulomb_excess = 0;    // the largest relative excess left at the end of a substep
  void add(const StepStats& other);
};

// Relative excess of friction over the Coulomb bound, sum_q max(0, |f_t,q| - mu lambda_q) /
// (mu sum_q lambda_q), of per-point friction forces and normal forces (3 per point and 1 per
// point, with unit normals, 3 per point); 0 without contact.
double coulomb_excess(const Eigen::VectorXd& friction_force, const Eigen::VectorXd& normal_force,
                      const Eigen::VectorXd& normals, double mu);

class ContactSimulation {
 public:
  // Contact acts on points of the boundary of `mesh` (contact_points.h); `solver` holds the elastic body, loads and
  // prescribed dofs. Obstacles keep their level sets (not owned) and start at `poses`. `supports` (not owned) are
  // further potentials of the body's boundary, e.g. the spring a lid rides on (lid_mount.h); they are not contact
  // forces.
  ContactSimulation(const TetMesh& mesh, StaticSolver& solver, std::vector<const LevelSet*> obstacles,
                    std::vector<RigidPose> poses, const ContactOptions& options,
                    const std::vector<const Potential*>& supports = {});

  // Moves the obstacles to `target` poses, marching x to equilibrium.
  StepStats step(Eigen::VectorXd& x, const std::vector<RigidPose>& target);
  // Solves at the current poses (e.g. the initial state, or after changing prescribed dofs).
  StepStats settle(Eigen::VectorXd& x);

  const std::vector<RigidPose>& poses() const { return poses_; }
  // Force the obstacles exert on each vertex (normal barrier plus friction), 3 per vertex.
  Eigen::VectorXd contact_forces(const Eigen::VectorXd& x) const;
  const BarrierContact& barrier() const { return *barrier_; }
  // The Coulomb excess (coulomb_excess) of the friction at x against the normal forces at x.
  double coulomb_excess_at(const Eigen::VectorXd& x) const;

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
