// The decision problem as an environment: deterministic steps, rewards, greedy roll-outs.
#pragma once

#include <pipe/vocab/decision_problem.h>

#include <Eigen/Core>

#include <vector>

namespace pipeline::qlearn {

struct Step {
  int next = -1;      // -1 after a failure
  double reward = 0;
  bool done = false;  // goal reached or failure
};

// Taking `action` in `state`: the observed successor with step_reward, goal_reward on arriving
// at a goal, failure_reward (and the end) for a pair no demonstration shows.
Step step(const DecisionProblem& problem, int state, int action);

// Greedy action (lowest index among equal values), or -1 for a goal state or a state without
// any observed action.
int greedy_action(const DecisionProblem& problem, const Eigen::MatrixXd& q, int state);
std::vector<int> greedy_policy(const DecisionProblem& problem, const Eigen::MatrixXd& q);

struct Rollout {
  std::vector<int> states;   // visited, starting state first
  std::vector<int> actions;  // taken
  double reward = 0;         // undiscounted cumulative reward
  bool reached_goal = false;
};

// Follows the greedy policy from `start` for at most max_steps steps.
Rollout greedy_rollout(const DecisionProblem& problem, const Eigen::MatrixXd& q, int start);

// Mean cumulative reward of the greedy policy over the start states (the evaluation of Fig. 7a).
double greedy_return(const DecisionProblem& problem, const Eigen::MatrixXd& q);

// Tracks the episode from which the greedy roll-outs from every start state stopped changing.
class ConvergenceTracker {
 public:
  void record(int episode, const DecisionProblem& problem, const Eigen::MatrixXd& q);
  // The first recorded episode whose roll-outs equal every later one's; -1 before any record.
  int converged_episode() const { return since_; }

 private:
  std::vector<std::vector<int>> last_;
  int since_ = -1;
};

}  // namespace pipeline::qlearn
