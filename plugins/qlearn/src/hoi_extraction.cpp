#include "hoi_extraction.h"

#include "environment.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <limits>

namespace pipeline::qlearn {
namespace {

std::vector<HoiUnit> demonstrated_changes(const DecisionProblem& problem, const Eigen::MatrixXd& q,
                                          const DemoWalk& walk, bool keep_unchanged, std::vector<std::string>& warnings) {
  std::vector<HoiUnit> units;
  for (size_t i = 0; i + 1 < walk.states.size(); ++i) {
    const int from = walk.states[i], to = walk.states[i + 1];
    if (from == to && !keep_unchanged) continue;
    if (from == to) {
      // Every force type that keeps the state has the same value, gamma V(s): the Q-table cannot
      // tell them apart, so the unit keeps the force the demonstrator applied (a grasp, a push).
      units.push_back({from, walk.force_types[i], to});
      continue;
    }
    int best = -1;
    double best_value = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < problem.actions(); ++k)
      if (problem.next_state(from, k) == to && q(from, k) > best_value) best = k, best_value = q(from, k);
    if (best < 0) {
      // The demonstration's own transition lost to a more frequent successor of the same pair.
      best = walk.force_types[i];
      warnings.push_back(fmt::format("demonstration '{}': no force type is known to change state {} into {}; its "
                                     "own force type {} is used",
                                     walk.demo_id, from, to, best));
    }
    units.push_back({from, best, to});
  }
  return units;
}

std::vector<HoiUnit> greedy_units(const DecisionProblem& problem, const Eigen::MatrixXd& q, const DemoWalk& walk,
                                  bool keep_unchanged, std::vector<std::string>& warnings) {
  const Rollout r = greedy_rollout(problem, q, walk.states.front());
  if (!r.reached_goal)
    warnings.push_back(fmt::format("demonstration '{}': the greedy policy from state {} does not reach the goal",
                                   walk.demo_id, walk.states.front()));
  std::vector<HoiUnit> units;
  for (size_t i = 0; i + 1 < r.states.size(); ++i)
    if (keep_unchanged || r.states[i] != r.states[i + 1]) units.push_back({r.states[i], r.actions[i], r.states[i + 1]});
  return units;
}

}  // namespace

HoiResult extract_hoi_units(const DecisionProblem& problem, const QTable& table, const HoiOptions& options) {
  if (table.q.rows() != problem.states() || table.q.cols() != problem.actions())
    throw Error(fmt::format("the Q-table is {} x {}, the problem has {} states and {} force types", table.q.rows(),
                            table.q.cols(), problem.states(), problem.actions()));
  HoiResult result;
  HoiSequences& out = result.sequences;
  out.force_means = problem.force_means;
  out.state_values = problem.state_values;
  for (const DemoWalk& walk : problem.demos) {
    if (!walk.reaches_goal || walk.states.empty()) {
      result.warnings.push_back(
          fmt::format("demonstration '{}' never reaches the goal and contributes no hoi sequence", walk.demo_id));
      continue;
    }
    out.demo_ids.push_back(walk.demo_id);
    out.sequences.push_back(options.mode == HoiMode::DemonstratedChanges
                                ? demonstrated_changes(problem, table.q, walk, options.keep_unchanged, result.warnings)
                                : greedy_units(problem, table.q, walk, options.keep_unchanged, result.warnings));
  }
  if (out.sequences.empty()) throw Error("no demonstration reaches the goal: no hoi sequence to emit");
  return result;
}

}  // namespace pipeline::qlearn
