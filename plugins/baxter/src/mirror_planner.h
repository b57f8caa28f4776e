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
// + = counter-clockwise seen from above), net sideways move (m, base x and y) and the gripper
// command (+1 close, -1 open, 0 none).
struct PrimitiveEffect {
  double rise = 0, turn = 0;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  int gripper = 0;
};
PrimitiveEffect primitive_effect(const Primitive& primitive);

// Whether a primitive agrees with a unit's state change (Delta d, Delta theta of the state
// values): for a change, a turn of the same sign, or a rise or descent of the sign of Delta d;
// for no change, a primitive that changes neither, i.e. no turn and no rise, and no descent
// unless the lid is `seated` (the unit starts at the lowest distance of the states: a lid on its
// bottle cannot go lower, so pressing it keeps its state while a turn would turn it).
bool agrees_with_state_change(const PrimitiveEffect& effect, double delta_distance, double delta_angle, bool seated);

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
  std::vector<size_t> least;           // per unit, the index of its least-KL primitive (eq. 8 alone)
  std::vector<double> tie_tolerance;   // per unit, the KL within which primitives tie (nats)
  std::vector<bool> admissible_found;  // per unit, false when match_state_change found no primitive that causes its change
};

// The KL (nats) within which two primitives tie for a unit: the larger of `floor` and the largest
// gap between the divergences of two primitives that are one motion mirrored: the clockwise and
// the counter-clockwise turn, and two opposite sideways moves (+x and -x, +y and -y), each a pure
// motion (nothing else). The gripper holds the lid between two pads placed symmetrically about
// its axis, so on a lid symmetric about that axis a mirror plane through it maps either motion
// of such a pair onto the other: their gap is what eq. 8 tells apart without any physical
// difference in the primitives, only from where the demonstration's force lies against the
// pads, whose placement round the lid is arbitrary. That is the resolution of KL for the unit.
// (Up and down are not such a pair: the lid stands on its base.) `kl_row` is the unit's KL to
// each primitive, `effects` their motions (empty: no pairs known, the floor alone).
double kl_tie_tolerance(const Eigen::VectorXd& kl_row, const std::vector<PrimitiveEffect>& effects, double floor);

struct MirrorOptions {
  double epsilon = 1e-6;
  size_t sequence = 0;  // which sequence of the parse input is the parse tree
  // The paper's rule (eq. 8 decides): the least KL divergence chooses; among the primitives whose
  // KL lies within the unit's tie tolerance of the least (kl_tie_tolerance), the least of those
  // that agree with the unit's state change (agrees_with_state_change) is chosen: the turn of the sign
  // of the unit's change of theta when both turns tie, the press rather than a turn when a unit
  // that keeps the seated lid's state ties them. A chosen primitive that causes a change is
  // repeated as often as its own motion fits it (steps_for_change).
  bool break_ties_by_state_change = true;
  double tie_tolerance = 0;  // nats, a floor under the turns' gap (0: the gap alone)
  // Our addition, off by default: take the argmin of eq. 8 only over primitives that agree with
  // the unit's state change, whatever their KL. The glove senses normal pressure only, so P(F_k)
  // of a twist looks much like that of a press (the demonstrator presses with the palm while it
  // twists; plugins/baxter/README.md).
  bool match_state_change = false;
  // The simulated responses are those of primitives started from a closed grasp (the fem plugin
  // grasps first): close the gripper before such a primitive when it is open.
  bool grasp_before_contact = true;
};

// `robot` gives the primitives' motions; it is needed unless all of break_ties_by_state_change,
// match_state_change and grasp_before_contact are off.
MirrorResult plan_mirroring(const HoiSequences& parse, const PrimitiveForces& primitives, const HoiSequences* corpus,
                            const RobotPrimitives* robot, const MirrorOptions& options);

}  // namespace pipeline::baxter
