#include <gtest/gtest.h>

#include "environment.h"
#include "learners.h"

#include <pipe/error.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace pipeline::qlearn {
namespace {

DecisionProblem problem_of(const Eigen::MatrixXi& next, std::vector<int> goals, std::vector<int> starts) {
  DecisionProblem p;
  p.distance_bins = static_cast<int>(next.rows());
  p.angle_bins = 1;
  p.next_state = next;
  p.state_values = Eigen::MatrixX2d::Zero(next.rows(), 2);
  p.goal_states = std::move(goals);
  p.start_states = std::move(starts);
  p.max_steps = 50;
  p.force_means = Eigen::MatrixXd::Zero(next.cols(), 1);
  return p;
}

// 0 -a0-> 1 -a2-> 3 (goal); 0 -a1-> 2 -a2-> 3; 2 -a0-> 1. Everything else fails.
DecisionProblem diamond() {
  Eigen::MatrixXi next = Eigen::MatrixXi::Constant(4, 3, -1);
  next(0, 0) = 1;
  next(0, 1) = 2;
  next(1, 2) = 3;
  next(2, 2) = 3;
  next(2, 0) = 1;
  return problem_of(next, {3}, {0});
}

TEST(Environment, RewardBookkeeping) {
  const DecisionProblem p = diamond();
  Step s = step(p, 0, 0);
  EXPECT_EQ(s.next, 1);
  EXPECT_EQ(s.reward, 0);
  EXPECT_FALSE(s.done);
  s = step(p, 1, 2);
  EXPECT_EQ(s.next, 3);
  EXPECT_EQ(s.reward, 1);
  EXPECT_TRUE(s.done);
  s = step(p, 1, 0);  // never demonstrated: failure
  EXPECT_EQ(s.next, -1);
  EXPECT_EQ(s.reward, -1);
  EXPECT_TRUE(s.done);
}

TEST(ValueIteration, MatchesTheKnownOptimalQ) {
  const DecisionProblem p = diamond();
  bool converged = false;
  const LearnerResult r = value_iteration(p, {}, converged);
  ASSERT_TRUE(converged);
  Eigen::MatrixXd expected(4, 3);
  expected << 0.99, 0.99, -1,  //
      -1, -1, 1,               //
      0.99, -1, 1,             //
      0, 0, 0;                 // goal: terminal
  EXPECT_TRUE(r.table.q.isApprox(expected, 1e-12)) << r.table.q;
  EXPECT_EQ(r.table.policy, (std::vector<int>{0, 2, 2, -1}));
  EXPECT_DOUBLE_EQ(r.table.greedy_return, 1.0);
  EXPECT_EQ(r.training.names.front(), "sweep");
}

TEST(QLearning, LearnsTheOptimalPolicyOfTheDiamond) {
  const DecisionProblem p = diamond();
  std::mt19937_64 rng(1);
  QLearningOptions options;
  options.episodes = 1500;
  const LearnerResult r = q_learning(p, options, rng);
  EXPECT_DOUBLE_EQ(r.table.greedy_return, 1.0);
  EXPECT_EQ(r.table.policy[1], 2);
  EXPECT_EQ(r.table.policy[2], 2);
  // Q-learning's values approach the exact ones where it explored.
  EXPECT_NEAR(r.table.q(1, 2), 1.0, 0.02);
  EXPECT_NEAR(r.table.q(0, r.table.policy[0]), 0.99, 0.05);
  // Curves: one training row per episode, an evaluation every 10 episodes.
  EXPECT_EQ(r.training.rows(), 1500u);
  ASSERT_EQ(r.evaluation.rows(), 150u);
  EXPECT_EQ(r.evaluation.numbers("episode")[0], 10);
  for (double ret : r.training.numbers("return")) EXPECT_TRUE(ret == -1 || ret == 0 || ret == 1);
  EXPECT_GT(r.table.converged_episode, 0);
  EXPECT_EQ(r.evaluation.numbers("mean_return").back(), 1.0);
  // Epsilon decays exponentially towards its floor.
  const auto& eps = r.training.numbers("epsilon");
  EXPECT_GT(eps.front(), eps.back());
  EXPECT_NEAR(eps.back(), options.epsilon_min + (1 - options.epsilon_min) * std::exp(-0.003 * 1500), 1e-12);
}

TEST(QLearning, GreedyPolicyIsOptimalOnARandomDemonstratedProblem) {
  // 25 states, 21 force types, transitions from 12 random walks that end at a goal, as
  // demonstrations would give.
  std::mt19937_64 gen(4);
  Eigen::MatrixXi next = Eigen::MatrixXi::Constant(25, 21, -1);
  std::uniform_int_distribution<int> state(0, 23), action(0, 20);
  std::vector<int> starts;
  for (int walk = 0; walk < 12; ++walk) {
    int s = state(gen);
    starts.push_back(s);
    for (int t = 0; t < 6; ++t) {
      const int a = action(gen);
      if (next(s, a) >= 0) {
        s = next(s, a);
        continue;
      }
      const int to = t == 5 ? 24 : state(gen);
      next(s, a) = to;
      s = to;
      if (to == 24) break;
    }
  }
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  const DecisionProblem p = problem_of(next, {24}, starts);
  bool converged = false;
  const LearnerResult exact = value_iteration(p, {}, converged);
  ASSERT_TRUE(converged);
  std::mt19937_64 rng(7);
  QLearningOptions options;
  // Deterministic dynamics make alpha = 1 exact (each update a Bellman backup); the values of
  // paths one step apart differ by only 1 %, so training runs until every path was explored.
  options.episodes = 40000;
  options.learning_rate = 1.0;
  options.epsilon_min = 0.1;
  options.epsilon_decay = 0.0002;
  const LearnerResult learned = q_learning(p, options, rng);
  EXPECT_DOUBLE_EQ(learned.table.greedy_return, exact.table.greedy_return);
  // Along its greedy paths, Q-learning picks actions that value iteration rates optimal.
  for (int start : p.start_states) {
    const Rollout path = greedy_rollout(p, learned.table.q, start);
    for (size_t i = 0; i < path.actions.size(); ++i) {
      const int s = path.states[i];
      EXPECT_NEAR(exact.table.q(s, path.actions[i]), exact.table.q.row(s).maxCoeff(), 1e-12)
          << "state " << s << " from start " << start;
    }
  }
}

TEST(Convergence, ReportsTheFirstEvaluationAfterWhichRolloutsStayPut) {
  const DecisionProblem p = diamond();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(4, 3);
  ConvergenceTracker tracker;
  tracker.record(10, p, q);  // greedy: action 0 then fail
  q(1, 2) = 0.5;
  tracker.record(20, p, q);  // 0 -a0-> 1 -a2-> goal
  tracker.record(30, p, q);
  EXPECT_EQ(tracker.converged_episode(), 20);
  q(0, 1) = 0.9;
  tracker.record(40, p, q);  // now via state 2: the path changed again
  EXPECT_EQ(tracker.converged_episode(), 40);
}

TEST(QLearning, RefusesBadOptions) {
  const DecisionProblem p = diamond();
  std::mt19937_64 rng(1);
  QLearningOptions options;
  options.learning_rate = 0;
  EXPECT_THROW(q_learning(p, options, rng), Error);
  options = {};
  options.epsilon_min = 0.5;
  options.epsilon_start = 0.1;
  EXPECT_THROW(q_learning(p, options, rng), Error);
  bool converged;
  ValueIterationOptions vi;
  vi.discount = 1.0;
  EXPECT_THROW(value_iteration(p, vi, converged), Error);
}

}  // namespace
}  // namespace pipeline::qlearn
