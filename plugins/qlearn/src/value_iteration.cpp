// Value iteration on the action values. With the deterministic, known dynamics the paper
// assumes, Q* solves Q(s, l) = r(s, l) + gamma max_k Q(s', l_k) exactly; Q-learning estimates the
// same fixed point from samples.
#include "environment.h"
#include "learners.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::qlearn {

LearnerResult value_iteration(const DecisionProblem& problem, const ValueIterationOptions& o, bool& converged) {
  if (!(o.discount >= 0 && o.discount < 1))
    throw Error(fmt::format("value iteration needs a discount in [0, 1), got {}", o.discount));
  if (o.max_sweeps < 1) throw Error(fmt::format("max_sweeps must be at least 1, got {}", o.max_sweeps));
  const int states = problem.states(), actions = problem.actions();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(states, actions);
  std::vector<double> sweep_column, residual_column, eval_sweep, eval_return;
  ConvergenceTracker convergence;
  converged = false;
  for (int sweep = 1; sweep <= o.max_sweeps; ++sweep) {
    Eigen::MatrixXd next(states, actions);
    for (int s = 0; s < states; ++s) {
      if (problem.is_goal(s)) {  // terminal: episodes end on arrival, nothing is chosen there
        next.row(s).setZero();
        continue;
      }
      for (int a = 0; a < actions; ++a) {
        const Step st = step(problem, s, a);
        next(s, a) = st.reward + (st.done ? 0.0 : o.discount * q.row(st.next).maxCoeff());
      }
    }
    const double residual = (next - q).cwiseAbs().maxCoeff();
    q = std::move(next);
    sweep_column.push_back(sweep);
    residual_column.push_back(residual);
    eval_sweep.push_back(sweep);
    eval_return.push_back(greedy_return(problem, q));
    convergence.record(sweep, problem, q);
    if (residual <= o.tolerance) {
      converged = true;
      break;
    }
  }
  LearnerResult result;
  result.table.learner = "value_iteration";
  result.table.q = q;
  result.table.policy = greedy_policy(problem, q);
  result.table.converged_episode = convergence.converged_episode();
  result.table.greedy_return = greedy_return(problem, q);
  result.training.add("sweep", sweep_column).add("residual", residual_column);
  result.evaluation.add("episode", eval_sweep).add("mean_return", eval_return);
  return result;
}

}  // namespace pipeline::qlearn
