// qlearn.value_iteration: the exact alternative to qlearn.q_learning, same outputs.
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/decision_problem.h>

namespace pipeline::qlearn {

struct ValueIterationStage : Stage {
  ValueIterationStage()
      : Stage("qlearn.value_iteration",
              "Solves the force-state decision problem exactly by value iteration on Q (the dynamics are "
              "deterministic and known from the demonstrations, as the mirroring paper assumes): the optimal "
              "Q-table and policy that Q-learning estimates, with the same outputs so either can feed "
              "qlearn.hoi_units. The training table holds the Bellman residual per sweep, the evaluation table the "
              "greedy return per sweep; converged_episode is the sweep from which the greedy roll-outs stopped "
              "changing.") {}
  Input<DecisionProblem> problem = input<DecisionProblem>("problem", "The decision problem.");
  Output<QTable> q_table = output<QTable>("q_table", "Optimal action values and policy.");
  Output<Table> training = output<Table>("training", "Columns sweep, residual.");
  Output<Table> evaluation = output<Table>("evaluation", "Columns episode (the sweep), mean_return.");
  Param<double> discount = param("discount", 0.99, "gamma (the paper: 0.99).").range(0, 0.999999);
  Param<double> tolerance = param("tolerance", 1e-12, "Stop when no Q value changes by more than this.").min(0);
  Param<int> max_sweeps = param("max_sweeps", 10000, "Sweep cap.").range(1, 10000000);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::qlearn
