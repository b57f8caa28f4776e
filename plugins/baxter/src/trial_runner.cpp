#include "trial_runner.h"

#include "action_runner.h"
#include "bottle_sim.h"
#include "ik.h"
#include "trajectory_builder.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <memory>

namespace pipeline::baxter {

Method method_from_name(const std::string& n) {
  if (n == "plan") return Method::Plan;
  if (n == "trajectory") return Method::Trajectory;
  if (n == "top_down") return Method::TopDown;
  if (n == "bottom_up") return Method::BottomUp;
  if (n == "combined") return Method::Combined;
  if (n == "online") return Method::Online;
  throw Error(fmt::format("unknown method '{}' (plan, trajectory, top_down, bottom_up, combined, online)", n));
}

namespace {

bool all_atomic(const RobotPrimitives& robot, const RobotPlan& plan) {
  for (const auto& s : plan.steps) {
    bool atomic = false;
    for (const auto& a : robot.actions) atomic = atomic || a.name == s.action;
    if (!atomic) return false;
  }
  return true;
}

// Executes what the record says on a world; returns whether the lid came off.
struct Execution {
  std::vector<std::string> actions;
  std::string refused_action, refused_because;  // a planned action the arm could not perform
  std::vector<std::string> moved_nothing;       // Cartesian paths the arm server did not follow
  bool opened = false;
};

Execution execute(const TrialSetup& s, Executor& sim, const TopDownTerm* top_down, std::mt19937_64& rng) {
  Execution e;
  // The original arm server's ways of carrying out commands (world.failure), in the simulated
  // world; a real robot behind a backend brings its own.
  ArmServer server;
  if (!s.backend) server.modes = arm_server_modes(s.world->failure);
  switch (s.method) {
    case Method::Plan: {
      if (!s.plan || s.plan->steps.empty()) throw Error("input 'plan' is required (and must not be empty) for method 'plan'");
      if (all_atomic(*s.robot, *s.plan)) {
        e.actions = run_actions(*s.robot, sim, s.plan->actions(), "input 'plan'", server);
      } else {
        sim.run(plan_trajectory(*s.robot, sim, *s.plan));
        e.actions = s.plan->actions();
      }
      break;
    }
    case Method::Trajectory: {
      if (!s.trajectory) throw Error("input 'trajectory' is required for method 'trajectory'");
      sim.run(*s.trajectory);
      e.actions = {"trajectory"};
      break;
    }
    default: {
      CompatOptions o = s.planner;
      o.mode = s.method == Method::TopDown ? PlannerMode::TopDown
               : s.method == Method::BottomUp ? PlannerMode::BottomUp
                                              : PlannerMode::Combined;
      CompatibilityPlanner planner(top_down, s.bottom_up, o);
      PlannedTrial t = run_planned_trial(*s.robot, sim, planner, o.max_actions, rng, server);
      e.actions = std::move(t.actions);
      e.refused_action = std::move(t.refused_action);
      e.refused_because = std::move(t.refused_because);
      break;
    }
  }
  e.moved_nothing = std::move(server.refused);
  e.opened = sim.task_complete();
  return e;
}

}  // namespace

JointTrajectory plan_trajectory(const RobotPrimitives& robot, const Executor& executor, const RobotPlan& plan) {
  TrajectoryBuilder b(robot, executor.grasp_pose(), {executor.joints(), executor.gripper_closed()});
  b.add("approach", "approach");
  for (size_t i = 0; i < plan.steps.size(); ++i) b.add(plan.steps[i].action, fmt::format("input 'plan', step {}", i));
  b.wait(robot.pause, "end");
  return b.build();
}

TrialRun run_trials(const TrialSetup& s, int trials, std::mt19937_64& rng) {
  if (trials < 1) throw Error("trials must be at least 1");
  if (s.method == Method::Online && !s.grammar_update)
    throw Error("input 'grammar_update' is required for method 'online' (thesis 6.2)");
  TrialRun out;
  std::shared_ptr<const TopDownTerm> top_down = s.top_down;
  for (int i = 0; i < trials; ++i) {
    const uint64_t seed = rng();
    std::mt19937_64 trial_rng(seed);
    std::unique_ptr<Executor> executor;
    if (s.backend) {
      ExecutionRequest request{s.robot, s.world, s.bottle, i, Joints(s.robot->arm.natural_pose), &trial_rng, s.cancelled};
      executor = s.backend->start_trial(request);
    } else {
      executor = std::make_unique<SimulatedBottle>(*s.robot, *s.world, s.bottle, Joints(s.robot->arm.natural_pose), &trial_rng);
    }
    Executor& sim = *executor;
    Execution e = execute(s, sim, top_down.get(), trial_rng);
    TrialRecord r;
    r.bottle = s.bottle;
    r.method = s.label;
    r.index = i;
    r.seed = seed;
    r.actions = e.actions;
    r.opened = e.opened;
    r.events = sim.events();
    for (const auto& path : e.moved_nothing) r.events.push_back("Cartesian path moved nothing: " + path);
    if (!e.refused_action.empty()) r.events.push_back(fmt::format("{} refused: {}", e.refused_action, e.refused_because));
    r.duration = sim.log().empty() ? 0 : sim.log().back().time;
    // The same actions under nominal physics and an ideal arm server (motions complete, none is
    // left out) tell an execution failure from an action failure.
    SimulatedBottle nominal(*s.robot, *s.world, s.bottle, Joints(s.robot->arm.natural_pose), nullptr);
    if (s.method == Method::Trajectory) {
      nominal.run(*s.trajectory);
    } else if (s.method == Method::Plan && !all_atomic(*s.robot, *s.plan)) {
      nominal.run(plan_trajectory(*s.robot, nominal, *s.plan));
    } else {
      std::vector<std::string> attempted = e.actions;
      if (!e.refused_action.empty()) attempted.push_back(e.refused_action);
      try {
        run_actions(*s.robot, nominal, attempted, "nominal re-run");
      } catch (const Unreachable&) {
        // Refused without noise too: the sequence itself leads the arm out of its reach.
      }
    }
    r.opens_nominally = nominal.task_complete();
    pool_into(out.action_stats, per_action_stats({sim.log()}));
    if (i == 0) {
      out.first_log = sim.log();
      if (const auto* world = dynamic_cast<const SimulatedBottle*>(&sim)) out.first_states = world->states();
    }
    if (s.method == Method::Online && r.opened) {
      // Thesis 6.2: a successful execution is added to the grammar before the next trial.
      out.learnt.push_back(r.actions);
      top_down = s.grammar_update->with_sequences(out.learnt);
      if (!top_down) throw Error("input 'grammar_update' returned no top-down term");
    }
    out.records.trials.push_back(std::move(r));
  }
  return out;
}

}  // namespace pipeline::baxter
