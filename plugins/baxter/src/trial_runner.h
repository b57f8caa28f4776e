// Runs N trials of one method on one bottle of the simulated world and records the facts the
// evaluation classifies: the actions executed (cut where the lid came off), whether the lid
// came off, and whether the same actions open the bottle under nominal physics.
#pragma once

#include "bottle_sim.h"
#include "compat_planner.h"
#include "recorded_wrench.h"

#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/executor.h>
#include <pipe/vocab/grammar_update.h>
#include <pipe/vocab/robot.h>
#include <pipe/vocab/trials.h>

#include <functional>
#include <random>

namespace pipeline::baxter {

enum class Method { Plan, Trajectory, TopDown, BottomUp, Combined, Online };
Method method_from_name(const std::string& name);

struct TrialSetup {
  const RobotPrimitives* robot = nullptr;
  const BottleWorld* world = nullptr;
  std::string bottle;
  Method method = Method::Plan;
  std::string label;  // the method's name in the tables
  const RobotPlan* plan = nullptr;
  const JointTrajectory* trajectory = nullptr;
  std::shared_ptr<const TopDownTerm> top_down;
  const BottomUpTerm* bottom_up = nullptr;
  const GrammarUpdate* grammar_update = nullptr;
  CompatOptions planner;
  // Runs the trials; nullptr: the simulated bottle world. The nominal re-run is always simulated.
  const ExecutionBackend* backend = nullptr;
  std::function<bool()> cancelled;  // polled by backends that move a real robot
};

struct TrialRun {
  TrialRecords records;
  std::vector<SensorSample> first_log;
  std::map<std::string, ChannelStats> action_stats;  // every trial's samples, pooled per action
  // The first trial's arm, fingers and lid per log sample, when it ran in the simulated world.
  std::vector<WorldState> first_states;
  std::vector<std::vector<std::string>> learnt;  // sequences fed to the grammar (online)
};

TrialRun run_trials(const TrialSetup& setup, int trials, std::mt19937_64& rng);

// A primitive plan as one trajectory from where `executor` stands: the approach, then the plan's
// primitives joined by the spline.
JointTrajectory plan_trajectory(const RobotPrimitives& robot, const Executor& executor, const RobotPlan& plan);

}  // namespace pipeline::baxter
