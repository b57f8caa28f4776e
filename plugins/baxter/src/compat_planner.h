// The compatibility planner (neural-compatibility paper, eq. 2-5): the next action minimises
// E = w_td E_top-down + w_bu E_bottom-up with E_top-down = -log p(pg_{k+1} | pg_k) from the
// grammar and E_bottom-up = -log p(a_{k+1} | a_k, f_k) from the embodiment and transition
// networks applied to the robot's haptic observation. The baselines are top-down only (a
// sentence sampled from the grammar, Table I) and bottom-up only (a Markovian choice from the
// haptic term, Table II). Online learning (thesis 6.2) feeds successful sequences back into the
// grammar through a GrammarUpdate.
#pragma once

#include "action_runner.h"
#include "executor.h"

#include <pipe/vocab/grammar_update.h>
#include <pipe/vocab/planning.h>
#include <pipe/vocab/robot.h>

#include <map>
#include <random>
#include <string>
#include <vector>

namespace pipeline::baxter {

enum class PlannerMode { TopDown, BottomUp, Combined };
PlannerMode planner_mode_from_name(const std::string& name);

struct CompatOptions {
  PlannerMode mode = PlannerMode::Combined;
  double w_top_down = 1.0, w_bottom_up = 1.0;
  int max_actions = 12;  // the original's bottom-up loop ran exactly 12 steps
  // The robot has no haptics before it touches the cap, so the action after `approach` is
  // sampled from the grammar (paper, discussion b); set false to plan it like the others.
  bool sample_after_approach = true;
  double probability_floor = 1e-12;  // p below this counts as this (log of zero)
};

class CompatibilityPlanner {
 public:
  // Either term may be null when the mode does not use it; a needed one missing throws.
  CompatibilityPlanner(const TopDownTerm* top_down, const BottomUpTerm* bottom_up, CompatOptions options);
  // The next action ("end" to stop) after `prefix`, given the latest observation.
  std::string next(const std::vector<std::string>& prefix, const Eigen::VectorXd& observation, std::mt19937_64& rng) const;
  // E for each candidate of the last call, for reports.
  const std::map<std::string, double>& last_energies() const { return energies_; }

 private:
  const TopDownTerm* td_;
  const BottomUpTerm* bu_;
  CompatOptions o_;
  mutable std::map<std::string, double> energies_;
};

std::string sample(const Distribution& d, std::mt19937_64& rng, const std::string& what);

// Plans and executes actions one at a time until "end", the lid comes off, the cap, or an action
// the arm cannot perform from where it is (an unreachable pose, when the server does not simply
// move nothing for it): the robot then stops, and `refused` says which action and why. That ends
// the trial; it is not an error of the run. The observation is read when each action starts.
struct PlannedTrial {
  std::vector<std::string> actions;  // executed
  std::string refused_action, refused_because;
};
PlannedTrial run_planned_trial(const RobotPrimitives& robot, Executor& executor, const CompatibilityPlanner& planner,
                               int max_actions, std::mt19937_64& rng, ArmServer& server);

}  // namespace pipeline::baxter
