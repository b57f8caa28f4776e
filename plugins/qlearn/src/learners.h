// Two learners for the force-state association, with the same outputs so a pipeline swaps one
// for the other: tabular Q-learning (mirroring paper, eq. 5), and exact value iteration, which
// the paper's assumption of deterministic, known dynamics makes possible.
#pragma once

#include <pipe/types.h>
#include <pipe/vocab/decision_problem.h>

#include <cstdint>
#include <functional>
#include <random>

namespace pipeline::qlearn {

struct QLearningOptions {
  int episodes = 2000;
  double learning_rate = 0.1;  // alpha
  double discount = 0.99;      // gamma, as in the paper
  // epsilon(episode) = epsilon_min + (epsilon_start - epsilon_min) * exp(-epsilon_decay * episode)
  double epsilon_start = 1.0, epsilon_min = 0.05, epsilon_decay = 0.003;
  int evaluate_every = 10;     // greedy evaluation period, in episodes (the paper: 10)
  std::function<void()> check_cancelled;
};

struct LearnerResult {
  QTable table;
  // How often each (state, force type) was updated; empty for value iteration, which computes
  // every cell. Cells never updated keep their initial value, which is no estimate.
  Eigen::MatrixXi visits;
  Table training;    // per episode (Q-learning) or sweep (value iteration)
  Table evaluation;  // episode, greedy mean return
};

// Throws pipeline::Error for options out of range.
LearnerResult q_learning(const DecisionProblem& problem, const QLearningOptions& options, std::mt19937_64& rng);

struct ValueIterationOptions {
  double discount = 0.99;
  double tolerance = 1e-12;  // on the largest change of Q in one sweep
  int max_sweeps = 10000;
};

// Also reports whether it converged within the sweep cap (`converged`).
LearnerResult value_iteration(const DecisionProblem& problem, const ValueIterationOptions& options, bool& converged);

}  // namespace pipeline::qlearn
