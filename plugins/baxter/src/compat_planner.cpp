#include "compat_planner.h"

#include "action_runner.h"
#include "ik.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pipeline::baxter {

PlannerMode planner_mode_from_name(const std::string& name) {
  if (name == "top_down") return PlannerMode::TopDown;
  if (name == "bottom_up") return PlannerMode::BottomUp;
  if (name == "combined" || name == "online") return PlannerMode::Combined;
  throw Error(fmt::format("unknown planner mode '{}' (top_down, bottom_up, combined, online)", name));
}

std::string sample(const Distribution& d, std::mt19937_64& rng, const std::string& what) {
  double total = 0;
  for (const auto& [name, p] : d.probabilities) {
    if (!(p >= 0) || !std::isfinite(p)) throw Error(fmt::format("{}: probability of '{}' is {}", what, name, p));
    total += p;
  }
  if (!(total > 0)) throw Error(fmt::format("{}: the distribution is empty", what));
  double u = std::uniform_real_distribution<double>(0, total)(rng);
  for (const auto& [name, p] : d.probabilities) {
    if (u < p) return name;
    u -= p;
  }
  return d.probabilities.rbegin()->first;
}

CompatibilityPlanner::CompatibilityPlanner(const TopDownTerm* td, const BottomUpTerm* bu, CompatOptions o)
    : td_(td), bu_(bu), o_(o) {
  if (o_.mode != PlannerMode::BottomUp && !td_) throw Error("input 'top_down' is required by this planner mode");
  if (o_.mode != PlannerMode::TopDown && !bu_) throw Error("input 'bottom_up' is required by this planner mode");
  if (o_.w_top_down < 0 || o_.w_bottom_up < 0) throw Error("planner weights must not be negative");
}

std::string CompatibilityPlanner::next(const std::vector<std::string>& prefix, const Eigen::VectorXd& obs,
                                       std::mt19937_64& rng) const {
  energies_.clear();
  if (o_.mode == PlannerMode::TopDown) return sample(td_->next(prefix), rng, "top-down term");
  // The original always starts with approach.
  if (prefix.empty()) return "approach";
  if (o_.sample_after_approach && prefix.size() == 1 && td_) return sample(td_->next(prefix), rng, "top-down term");
  const Distribution bu = bu_->next(obs, prefix.back());
  auto energy = [&](double p) { return -std::log(std::max(p, o_.probability_floor)); };
  std::map<std::string, double> candidates;
  if (o_.mode == PlannerMode::BottomUp) {
    for (const auto& [name, p] : bu.probabilities) candidates[name] = energy(p);
  } else {
    // Only grammatical actions are candidates: outside the grammar's support E_top-down = inf.
    const Distribution td = td_->next(prefix);
    for (const auto& [name, p] : td.probabilities) {
      if (!(p > 0)) continue;
      auto it = bu.probabilities.find(name);
      candidates[name] = o_.w_top_down * energy(p) + o_.w_bottom_up * energy(it == bu.probabilities.end() ? 0.0 : it->second);
    }
  }
  if (candidates.empty()) return "end";
  energies_ = candidates;
  std::string best;
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& [name, e] : candidates)
    if (e < lowest) lowest = e, best = name;  // ties: the first in name order
  return best;
}

PlannedTrial run_planned_trial(const RobotPrimitives& robot, Executor& executor, const CompatibilityPlanner& planner,
                               int max_actions, std::mt19937_64& rng, ArmServer& server) {
  PlannedTrial trial;
  std::vector<std::string>& done = trial.actions;
  while (static_cast<int>(done.size()) < max_actions && !executor.task_complete()) {
    const std::string action = planner.next(done, executor.observation(), rng);
    if (action == "end" || action.empty()) break;
    try {
      run_action(robot, executor, action, fmt::format("planned action {} ({})", done.size(), action), server);
    } catch (const Unreachable& e) {
      trial.refused_action = action;
      trial.refused_because = e.what();
      break;
    }
    done.push_back(action);
  }
  finish_motion(executor, server);
  return trial;
}

}  // namespace pipeline::baxter
