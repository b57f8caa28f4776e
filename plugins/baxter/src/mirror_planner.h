// The mirroring planner (mirroring paper, section 3.3): for every hoi unit of a sampled parse
// tree, the robot primitive whose simulated force distribution is closest in KL divergence to
// the demonstrated force type's (eq. 7-8), after repairing discontinuities in object state
// space with the force type of the nearest state change (eq. 11).
#pragma once

#include <pipe/vocab/hoi.h>
#include <pipe/vocab/primitive_forces.h>
#include <pipe/vocab/robot.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline::baxter {

// P(F) = F / Z over the vertices (eq. 7). KL needs P(F_m^sim)(v) > 0 wherever P(F_k)(v) > 0,
// and a primitive without contact has F = 0 everywhere, so both distributions are smoothed:
// P = (F / Z + epsilon) / (1 + V epsilon), i.e. a uniform mixture of weight V epsilon; an
// all-zero F becomes the uniform distribution. `what` names the input in errors.
Eigen::VectorXd force_distribution(const Eigen::VectorXd& magnitudes, double epsilon, const std::string& what);
double kl_divergence(const Eigen::VectorXd& p, const Eigen::VectorXd& q);

struct RepairedUnit {
  HoiUnit unit;
  bool inserted = false;  // added by the state-space repair
};

// Inserts, between consecutive units whose post- and pre-state differ, the force type whose
// mean state change (over `corpus`) is nearest in L2 to the gap (eq. 11). `state_values` are
// the (d, theta) of each state index.
std::vector<RepairedUnit> repair_state_discontinuities(const std::vector<HoiUnit>& units,
                                                       const std::vector<std::vector<HoiUnit>>& corpus,
                                                       const Eigen::MatrixX2d& state_values, const std::string& what);

struct MirrorResult {
  RobotPlan plan;
  Eigen::MatrixXd kl;  // hoi unit (after repair) x primitive: KL(P(F_k) || P(F_m^sim)), the paper's Fig. 8b
  std::vector<std::string> primitive_names;
  std::vector<RepairedUnit> units;
};

struct MirrorOptions {
  double epsilon = 1e-6;
  size_t sequence = 0;  // which sequence of the parse input is the parse tree
};

MirrorResult plan_mirroring(const HoiSequences& parse, const PrimitiveForces& primitives, const HoiSequences* corpus,
                            const MirrorOptions& options);

}  // namespace pipeline::baxter
