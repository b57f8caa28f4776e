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

// F_m^sim of eq. 7: the primitive's force magnitude per vertex (from its force vectors when it
// carries no magnitudes). `what` names the input in errors.
Eigen::VectorXd primitive_magnitudes(const PrimitiveForce& primitive, Eigen::Index vertices, const std::string& what);

struct RepairedUnit {
  HoiUnit unit;
  bool inserted = false;  // added by the state-space repair
  // The plan step's origin: "repair:state" for an inserted unit, else "hoi".
  const char* origin() const { return inserted ? "repair:state" : "hoi"; }
};

// Whether some unit's post-state differs from the next unit's pre-state.
bool has_state_discontinuity(const std::vector<HoiUnit>& units);

// Inserts, between consecutive units whose post- and pre-state differ, the force type whose
// mean state change (over `corpus`) is nearest in L2 to the gap (eq. 11). `state_values` are
// the (d, theta) of each state index.
std::vector<RepairedUnit> repair_state_discontinuities(const std::vector<HoiUnit>& units,
                                                       const std::vector<std::vector<HoiUnit>>& corpus,
                                                       const Eigen::MatrixX2d& state_values, const std::string& what);

// What a primitive does to the lid, from its motion steps: net rise (m, base z), net turn (rad,
// + = counter-clockwise seen from above) and the gripper command (+1 close, -1 open, 0 none).
struct PrimitiveEffect {
  double rise = 0, turn = 0;
  int gripper = 0;
};
PrimitiveEffect primitive_effect(const Primitive& primitive);

// Whether a primitive can cause a unit's state change (Delta d, Delta theta of the state
// values): a turn of the same sign, or a rise or descent of the sign of Delta d. Every
// primitive can serve a unit without a state change.
bool causes_state_change(const PrimitiveEffect& effect, double delta_distance, double delta_angle);

// A primitive is one small step of the robot: a unit's change takes as many steps as it is long
// in the component the primitive changes, measured in the primitive's own rise (m) or turn (rad),
// the states being in the demonstrated bottle's metres and radians (qlearn.build_problem); at
// least one.
int steps_for_change(const PrimitiveEffect& effect, double delta_distance, double delta_angle);

struct MirrorResult {
  RobotPlan plan;      // the chosen primitive of every unit, with the grasps inserted before them
  Eigen::MatrixXd kl;  // hoi unit (after repair) x primitive: KL(P(F_k) || P(F_m^sim)), the paper's Fig. 8b
  std::vector<std::string> primitive_names;
  std::vector<RepairedUnit> units;
  std::vector<size_t> chosen;          // per unit, the index of its primitive in primitive_names
  std::vector<bool> admissible_found;  // per unit, false when no primitive could cause its state change
};

struct MirrorOptions {
  double epsilon = 1e-6;
  size_t sequence = 0;  // which sequence of the parse input is the parse tree
  // Take the argmin of eq. 8 only over primitives that can cause the unit's state change (see
  // causes_state_change), repeated as often as its own motion fits the change (steps_for_change): the
  // glove senses normal pressure only, so P(F_k) of a twist looks like that of a hold, and a
  // clockwise turn like a counter-clockwise one.
  bool match_state_change = true;
  // The simulated responses are those of primitives started from a closed grasp (the fem plugin
  // grasps first): close the gripper before such a primitive when it is open.
  bool grasp_before_contact = true;
};

// `robot` gives the primitives' motions; it is needed when either option above is on.
MirrorResult plan_mirroring(const HoiSequences& parse, const PrimitiveForces& primitives, const HoiSequences* corpus,
                            const RobotPrimitives* robot, const MirrorOptions& options);

}  // namespace pipeline::baxter
