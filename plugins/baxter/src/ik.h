// Damped-least-squares inverse kinematics of the tool pose, and Cartesian straight-line paths
// built from it (the original system used MoveIt's computeCartesianPath with 1 mm steps and
// accepted a path only when all of it was feasible; so does cartesian_path).
#pragma once

#include "kinematics.h"

#include <pipe/error.h>

#include <vector>

namespace pipeline::baxter {

struct IkOptions {
  double damping = 0.05;            // lambda of (J J^T + lambda^2 I)^-1
  double position_tolerance = 1e-4;  // m
  double orientation_tolerance = 1e-3;  // rad
  double max_step = 0.2;            // rad per iteration per joint
  int max_iterations = 300;
  double limit_margin = 1e-3;       // rad kept from every joint limit
  bool position_only = false;       // ignore orientation
};

struct IkResult {
  Joints q = Joints::Zero();
  bool converged = false;
  int iterations = 0;
  double position_error = 0, orientation_error = 0;
};

// A pose the arm cannot reach from where it is. Planners treat it as the end of a trial (the
// robot refuses the motion); for a fixed plan it is an error of the input.
class Unreachable : public Error {
 public:
  using Error::Error;
};

IkResult solve_ik(const ArmModel& arm, const Eigen::Isometry3d& target, const Joints& seed,
                  const IkOptions& options = {});

// The joint waypoints of a straight tool motion from the pose at q0 to `target`, one per `step`
// metres (or per `step_angle` radians of rotation). Throws Unreachable naming `what` when a
// waypoint is unreachable within the joint limits.
std::vector<Joints> cartesian_path(const ArmModel& arm, const Joints& q0, const Eigen::Isometry3d& target,
                                   const std::string& what, double step = 0.001, double step_angle = 0.01,
                                   const IkOptions& options = {});

}  // namespace pipeline::baxter
