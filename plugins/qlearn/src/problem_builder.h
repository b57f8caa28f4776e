// Builds the decision problem of the mirroring paper (section 3.1, eq. 4): per force segment the
// mean relative distance d and angle theta of lid and bottle, normalised to [0, 1] and quantized
// into a grid of states; actions are the force types; the transitions the demonstrations show.
#pragma once

#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/object_state.h>

#include <string>
#include <vector>

namespace pipeline::qlearn {

struct ProblemOptions {
  int distance_bins = 5;  // 5 x 5 = 25 states, as in the paper
  int angle_bins = 5;
  // A state is a goal (lid off) when its distance bin is at or above the bin holding this
  // normalised distance.
  double goal_distance = 0.8;
  double goal_reward = 1, failure_reward = -1, step_reward = 0;
  int max_steps = 100;
};

struct BuiltProblem {
  DecisionProblem problem;
  std::vector<std::string> warnings;  // for the run record
};

// Throws pipeline::Error when a demonstration has no object states, states are NaN, no
// demonstration reaches the goal, or the options are out of range.
BuiltProblem build_problem(const ForceTypes& forces, const ObjectStates& states, const ProblemOptions& options);

// Mean (d, theta) of every segment of every demonstration, in ForceTypes::segments order, in the
// units of `states` (not yet normalised).
Eigen::MatrixX2d segment_states(const ForceTypes& forces, const ObjectStates& states);

}  // namespace pipeline::qlearn
