// qlearn.q_learning: tabular Q-learning of force-state associations (mirroring paper, eq. 5).
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/decision_problem.h>

namespace pipeline::qlearn {

struct QLearningStage : Stage {
  QLearningStage()
      : Stage("qlearn.q_learning",
              "Associates force types with state changes by tabular Q-learning (mirroring paper, eq. 5, section "
              "4.2): episodes start at a demonstrated start state, actions are chosen epsilon-greedily with "
              "exponentially decaying epsilon, and the greedy policy is evaluated every evaluate_every episodes. "
              "Outputs the Q-table with its greedy policy and the episode from which that policy's roll-outs "
              "stopped changing (the paper: about 900), the training and evaluation reward curves (Fig. 7a, also "
              "plotted to rewards.svg) and a heatmap of the Q-table (Fig. 7b, q_table.svg).") {}
  Input<DecisionProblem> problem = input<DecisionProblem>("problem", "The decision problem.");
  Output<QTable> q_table = output<QTable>("q_table", "Learned action values and greedy policy.");
  Output<Table> training = output<Table>("training", "Columns episode, return, epsilon, steps.");
  Output<Table> evaluation = output<Table>("evaluation", "Columns episode, mean_return (greedy policy).");
  Param<int> episodes = param("episodes", 2000, "Training episodes.").range(1, 10000000);
  Param<double> learning_rate = param("learning_rate", 0.1, "alpha of eq. 5.").range(1e-9, 1);
  Param<double> discount = param("discount", 0.99, "gamma of eq. 5 (the paper: 0.99).").range(0, 1);
  Param<double> epsilon_start = param("epsilon_start", 1.0, "Exploration rate at episode 0.").range(0, 1);
  Param<double> epsilon_min = param("epsilon_min", 0.05, "Exploration rate it decays towards.").range(0, 1);
  Param<double> epsilon_decay =
      param("epsilon_decay", 0.003, "Exponential decay rate of epsilon, per episode.").min(0).unit("1/episode");
  Param<int> evaluate_every = param("evaluate_every", 10, "Greedy evaluation period (the paper: 10).").range(1, 1000000);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::qlearn
