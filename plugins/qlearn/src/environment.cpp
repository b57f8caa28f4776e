#include "environment.h"

namespace pipeline::qlearn {

Step step(const DecisionProblem& problem, int state, int action) {
  const int next = problem.next_state(state, action);
  if (next < 0) return {-1, problem.failure_reward, true};
  if (problem.is_goal(next)) return {next, problem.goal_reward, true};
  return {next, problem.step_reward, false};
}

int greedy_action(const DecisionProblem& problem, const Eigen::MatrixXd& q, int state) {
  if (problem.is_goal(state) || (problem.next_state.row(state).array() < 0).all()) return -1;
  Eigen::Index best;
  q.row(state).maxCoeff(&best);
  return static_cast<int>(best);
}

std::vector<int> greedy_policy(const DecisionProblem& problem, const Eigen::MatrixXd& q) {
  std::vector<int> policy(static_cast<size_t>(problem.states()));
  for (int s = 0; s < problem.states(); ++s) policy[static_cast<size_t>(s)] = greedy_action(problem, q, s);
  return policy;
}

Rollout greedy_rollout(const DecisionProblem& problem, const Eigen::MatrixXd& q, int start) {
  Rollout r;
  r.states.push_back(start);
  int state = start;
  for (int t = 0; t < problem.max_steps; ++t) {
    Eigen::Index action;
    q.row(state).maxCoeff(&action);
    const Step s = step(problem, state, static_cast<int>(action));
    r.actions.push_back(static_cast<int>(action));
    r.reward += s.reward;
    if (s.next >= 0) r.states.push_back(s.next);
    if (s.done) {
      r.reached_goal = s.next >= 0;
      break;
    }
    state = s.next;
  }
  return r;
}

double greedy_return(const DecisionProblem& problem, const Eigen::MatrixXd& q) {
  double total = 0;
  for (int start : problem.start_states) total += greedy_rollout(problem, q, start).reward;
  return problem.start_states.empty() ? 0 : total / static_cast<double>(problem.start_states.size());
}

void ConvergenceTracker::record(int episode, const DecisionProblem& problem, const Eigen::MatrixXd& q) {
  std::vector<std::vector<int>> paths;
  for (int start : problem.start_states) {
    const Rollout r = greedy_rollout(problem, q, start);
    paths.push_back(r.actions);
  }
  if (since_ < 0 || paths != last_) since_ = episode;
  last_ = std::move(paths);
}

}  // namespace pipeline::qlearn
