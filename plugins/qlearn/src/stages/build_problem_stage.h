// qlearn.build_problem: the decision problem from force segments and object states.
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/object_state.h>

namespace pipeline::qlearn {

struct BuildProblemStage : Stage {
  BuildProblemStage()
      : Stage("qlearn.build_problem",
              "Builds the decision problem that associates force types with object-state changes (mirroring paper, "
              "section 3.1, eq. 4): every force segment's mean lid-bottle distance d and angle theta, normalised "
              "to [0, 1] over all demonstrations and quantized into a distance_bins x angle_bins grid, is a state; "
              "the force types are the actions; the transitions are the ones the demonstrations show "
              "(deterministic, the most frequent successor where they disagree). Reward goal_reward on reaching a "
              "goal state (lid off), failure_reward for a force type never observed in a state, step_reward "
              "otherwise. Demonstrations that never reach the goal are reported in the run record.") {}
  Input<ForceTypes> force_types = input<ForceTypes>("force_types", "Force segments and mean forces.");
  Input<ObjectStates> states = input<ObjectStates>("states", "Lid-bottle distance and angle, per frame or segment.");
  Output<DecisionProblem> problem = output<DecisionProblem>("problem", "States, actions, observed transitions.");
  Param<int> distance_bins = param("distance_bins", 5, "Quantization levels of d (5 x 5 = the paper's 25 states).")
                                 .range(1, 100);
  Param<int> angle_bins = param("angle_bins", 5, "Quantization levels of theta.").range(1, 100);
  Param<double> goal_distance =
      param("goal_distance", 0.8, "Normalised distance at which the lid is off; states in its distance bin and "
                                  "above are goals.")
          .range(0, 1);
  Param<double> goal_reward = param("goal_reward", 1.0, "Reward on reaching the goal (the paper: +1).");
  Param<double> failure_reward =
      param("failure_reward", -1.0, "Reward for a force type no demonstration applied in that state (the paper: -1).");
  Param<double> step_reward = param("step_reward", 0.0, "Reward of every other step (the paper: 0).");
  Param<int> max_steps = param("max_steps", 100, "Episode length cap; longer episodes end without reward.")
                             .range(1, 1000000);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::qlearn
