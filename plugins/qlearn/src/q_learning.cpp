// Tabular Q-learning (Watkins 1989) as the mirroring paper uses it (eq. 5):
//   Q(s, l) <- (1 - alpha) Q(s, l) + alpha [ r(s, l) + gamma max_k Q(s', l_k) ]
// with epsilon-greedy exploration decaying exponentially over episodes, and a greedy evaluation
// every few episodes (Fig. 7a).
#include "environment.h"
#include "learners.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>

namespace pipeline::qlearn {
namespace {

// Greedy with random tie-breaking: at the start every value is 0 and a fixed tie-break would
// always try the same force type first.
int greedy_with_ties(const Eigen::MatrixXd& q, int state, std::mt19937_64& rng) {
  const double best = q.row(state).maxCoeff();
  int ties = 0, chosen = 0;
  for (int a = 0; a < q.cols(); ++a)
    if (q(state, a) == best && std::uniform_int_distribution<int>(0, ties++)(rng) == 0) chosen = a;
  return chosen;
}

}  // namespace

LearnerResult q_learning(const DecisionProblem& problem, const QLearningOptions& o, std::mt19937_64& rng) {
  if (o.episodes < 1) throw Error(fmt::format("episodes must be at least 1, got {}", o.episodes));
  if (!(o.learning_rate > 0 && o.learning_rate <= 1))
    throw Error(fmt::format("learning_rate must be in (0, 1], got {}", o.learning_rate));
  if (!(o.discount >= 0 && o.discount <= 1)) throw Error(fmt::format("discount must be in [0, 1], got {}", o.discount));
  if (!(o.epsilon_min >= 0 && o.epsilon_min <= o.epsilon_start && o.epsilon_start <= 1))
    throw Error(fmt::format("need 0 <= epsilon_min ({}) <= epsilon_start ({}) <= 1", o.epsilon_min, o.epsilon_start));
  if (o.evaluate_every < 1) throw Error(fmt::format("evaluate_every must be at least 1, got {}", o.evaluate_every));
  if (problem.start_states.empty()) throw Error("the decision problem has no start state");

  const int actions = problem.actions();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(problem.states(), actions);
  Eigen::MatrixXi visits = Eigen::MatrixXi::Zero(problem.states(), actions);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> any_action(0, actions - 1);
  std::uniform_int_distribution<size_t> any_start(0, problem.start_states.size() - 1);
  std::vector<double> episode_column, return_column, epsilon_column, steps_column, eval_episode, eval_return;
  ConvergenceTracker convergence;

  for (int episode = 1; episode <= o.episodes; ++episode) {
    if (o.check_cancelled && episode % 100 == 0) o.check_cancelled();
    const double epsilon = o.epsilon_min + (o.epsilon_start - o.epsilon_min) * std::exp(-o.epsilon_decay * episode);
    int state = problem.start_states[any_start(rng)];
    double cumulative = 0;
    int steps = 0;
    for (; steps < problem.max_steps; ++steps) {
      const int action = unit(rng) < epsilon ? any_action(rng) : greedy_with_ties(q, state, rng);
      const Step s = step(problem, state, action);
      const double future = s.done ? 0.0 : q.row(s.next).maxCoeff();
      q(state, action) = (1 - o.learning_rate) * q(state, action) + o.learning_rate * (s.reward + o.discount * future);
      ++visits(state, action);
      cumulative += s.reward;
      if (s.done) {
        ++steps;
        break;
      }
      state = s.next;
    }
    episode_column.push_back(episode);
    return_column.push_back(cumulative);
    epsilon_column.push_back(epsilon);
    steps_column.push_back(steps);
    if (episode % o.evaluate_every == 0) {
      eval_episode.push_back(episode);
      eval_return.push_back(greedy_return(problem, q));
      convergence.record(episode, problem, q);
    }
  }

  LearnerResult result;
  result.table.learner = "q_learning";
  result.table.q = q;
  result.visits = std::move(visits);
  result.table.policy = greedy_policy(problem, q);
  result.table.converged_episode = convergence.converged_episode();
  result.table.greedy_return = greedy_return(problem, q);
  result.training.add("episode", episode_column)
      .add("return", return_column)
      .add("epsilon", epsilon_column)
      .add("steps", steps_column);
  result.evaluation.add("episode", eval_episode).add("mean_return", eval_return);
  return result;
}

}  // namespace pipeline::qlearn
