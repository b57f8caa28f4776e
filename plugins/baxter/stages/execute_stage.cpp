#include "stages.h"

#include "trial_runner.h"
#include "wrench_figure.h"

#include <pipe/io.h>
#include <pipe/vocab/executor.h>
#include <pipe/vocab/grammar_update.h>
#include <pipe/vocab/planning.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <set>

namespace pipeline::baxter {

namespace {

void add_world_states(Table& table, const std::vector<WorldState>& states) {
  std::vector<std::vector<double>> columns(12);
  for (const WorldState& w : states) {
    for (int j = 0; j < 7; ++j) columns[static_cast<size_t>(j)].push_back(w.q[j]);
    columns[7].push_back(w.opening);
    for (int c = 0; c < 3; ++c) columns[static_cast<size_t>(8 + c)].push_back(w.lid_top[c]);
    columns[11].push_back(w.lid_angle);
  }
  const char* names[12] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2", "opening", "lid_x", "lid_y", "lid_z", "lid_angle"};
  for (size_t c = 0; c < columns.size(); ++c) table.add(names[c], columns[c]);
}

}  // namespace

struct ExecuteStage : Stage {
  ExecuteStage()
      : Stage("baxter.execute",
              "Runs N trials of one method on one bottle of the simulated world (the embedded execution backend): a "
              "fixed plan of primitives or atomic actions, a joint trajectory (the trajectory baseline), or the "
              "compatibility planner: top-down only (a sentence sampled from the grammar), bottom-up only (Markovian, "
              "from the haptic term), combined (argmin of w_td E_top-down + w_bu E_bottom-up, eq. 2-5) or online "
              "(combined, updating the grammar with every successful sequence, thesis 6.2). Each trial draws its "
              "physical parameters from the world's noise; each is re-run under nominal physics to tell execution "
              "failures from action failures. Draws the first trial's wrist force/torque and gripper reading "
              "(wrench_<channel>.svg), with the real executions' envelope of the bottle behind each action when "
              "'recorded' is given, and tabulates all trials' per-action means against it (wrench_envelope.md).") {}
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "Arm and primitive dictionary.");
  Input<BottleWorld> world = input<BottleWorld>("world", "Bottles and physics.");
  Input<RobotPlan> plan = optional_input<RobotPlan>("plan", "For method 'plan'.");
  Input<JointTrajectory> trajectory = optional_input<JointTrajectory>("trajectory", "For method 'trajectory'.");
  Input<TopDownTerm> top_down = optional_input<TopDownTerm>("top_down", "Grammar prefix term, for the planner methods.");
  Input<BottomUpTerm> bottom_up = optional_input<BottomUpTerm>("bottom_up", "Haptic term, for bottom_up, combined, online.");
  Input<GrammarUpdate> grammar_update = optional_input<GrammarUpdate>("grammar_update", "For method 'online'.");
  Input<ExecutionBackend> backend = optional_input<ExecutionBackend>(
      "backend", "Runs the trials (e.g. a real Baxter); absent: the simulated bottle world. The nominal re-run is simulated.");
  Input<Table> recorded = optional_input<Table>(
      "recorded", "baxter.recorded_wrench's statistics of the real executions, drawn behind the trials' (bottles that name a recording).");
  Output<TrialRecords> trials = output<TrialRecords>("trials", "One record per trial.");
  Output<Table> log = output<Table>(
      "log", "The first trial's sensor log in the recordings' layout; in the simulated world also, per sample, the "
             "joints (s0..w2, rad), the finger opening (m), the cap's top centre (lid_x, lid_y, lid_z, m, base frame) "
             "and the lid's turn (lid_angle, rad), for baxter.trial_viewer.");
  Param<std::string> bottle = param("bottle", "compatibility/1", "Bottle id (paper/number).");
  Param<std::string> method = param("method", "plan", "How actions are chosen.")
                                  .choices({"plan", "trajectory", "top_down", "bottom_up", "combined", "online"});
  Param<std::string> label = param("label", "", "The method's name in the tables (default: mirroring for plan, baseline for trajectory, else the method).");
  Param<int64_t> trials_count = param("trials", int64_t{20}, "Number of trials.").range(1, 10000);
  Param<double> w_top_down = param("w_top_down", 1.0, "Weight of E_top-down.").range(0, 100);
  Param<double> w_bottom_up = param("w_bottom_up", 1.0, "Weight of E_bottom-up.").range(0, 100);
  Param<int64_t> max_actions = param("max_actions", int64_t{12}, "Cap on planned actions per trial.").range(1, 100);
  Param<bool> sample_after_approach = param("sample_after_approach", true, "Sample the action after approach from the grammar.");
  Param<std::vector<std::string>> actions =
      param("actions", std::vector<std::string>{}, "For method 'plan' without a 'plan' input: the actions or primitives to run.");

  void write_wrench(Context& ctx, const BottleWorld& w, const TrialSetup& s, const TrialRun& run) const {
    ActionEnvelopes envelopes;
    std::string source;
    const std::string& recording = w.bottle(s.bottle).recording;
    if (ctx.has(recorded) && !recording.empty()) {
      const auto actions = recorded_actions_from(*ctx.get(recorded));
      envelopes = envelopes_of(actions, recording);
      std::set<std::string> days;
      for (const auto& a : actions)
        if (a.recording == recording) days.insert(a.day);
      source = fmt::format("{} of {}", recording, fmt::join(days, " and "));
      if (envelopes.empty()) ctx.log().warn("input 'recorded' has no recording of {} ({})", recording, s.bottle);
    }
    const std::string what = fmt::format("trial 1 of {} on {}", s.label, s.bottle);
    write_wrench_figures(ctx.artifacts(), what, run.first_log, envelopes, recording + " recorded, mean ± sd");
    if (!envelopes.empty())
      io::write_file_atomic(ctx.artifacts() / "wrench_envelope.md",
                            envelope_table(run.action_stats, run.records.trials.size(), envelopes, source));
  }

  void run(Context& ctx) const override {
    auto r = ctx.get(robot);
    auto w = ctx.get(world);
    TrialSetup s;
    s.robot = r.get();
    s.world = w.get();
    s.bottle = ctx.param(bottle);
    w->bottle(s.bottle);  // names the bottle before any work
    const std::string m = ctx.param(method);
    s.method = method_from_name(m);
    s.label = ctx.param(label);
    if (s.label.empty()) s.label = m == "plan" ? "mirroring" : m == "trajectory" ? "baseline" : m;
    std::shared_ptr<const RobotPlan> p;
    std::shared_ptr<const JointTrajectory> t;
    std::shared_ptr<const BottomUpTerm> bu;
    std::shared_ptr<const GrammarUpdate> gu;
    if (ctx.has(plan)) {
      s.plan = (p = ctx.get(plan)).get();
    } else if (!ctx.param(actions).empty()) {
      auto scripted = std::make_shared<RobotPlan>();
      for (const auto& a : ctx.param(actions)) scripted->steps.push_back({a, "script"});
      s.plan = (p = scripted).get();
    }
    if (ctx.has(trajectory)) s.trajectory = (t = ctx.get(trajectory)).get();
    if (ctx.has(top_down)) s.top_down = ctx.get(top_down);
    if (ctx.has(bottom_up)) s.bottom_up = (bu = ctx.get(bottom_up)).get();
    if (ctx.has(grammar_update)) s.grammar_update = (gu = ctx.get(grammar_update)).get();
    s.planner.w_top_down = ctx.param(w_top_down);
    s.planner.w_bottom_up = ctx.param(w_bottom_up);
    s.planner.max_actions = static_cast<int>(ctx.param(max_actions));
    s.planner.sample_after_approach = ctx.param(sample_after_approach);
    std::shared_ptr<const ExecutionBackend> be;
    if (ctx.has(backend)) {
      s.backend = (be = ctx.get(backend)).get();
      ctx.log().info("executing on {}", be->describe());
    }
    s.cancelled = [&ctx] { return ctx.cancelled(); };
    TrialRun run = run_trials(s, static_cast<int>(ctx.param(trials_count)), ctx.rng());
    size_t opened = 0;
    for (const auto& rec : run.records.trials) opened += rec.opened;
    ctx.log().info("{} on {}: {} of {} trials opened the bottle", s.label, s.bottle, opened, run.records.trials.size());
    write_wrench(ctx, *w, s, run);
    Table log_table;
    std::vector<double> time, grip;
    std::vector<std::vector<double>> wrench(6);
    std::vector<std::string> labels;
    for (const auto& smp : run.first_log) {
      time.push_back(smp.time);
      for (int c = 0; c < 6; ++c) wrench[static_cast<size_t>(c)].push_back(smp.wrench[c]);
      grip.push_back(smp.gripper);
      labels.push_back(smp.label);
    }
    log_table.add("time", time);
    const char* names[6] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};
    for (int c = 0; c < 6; ++c) log_table.add(names[c], wrench[static_cast<size_t>(c)]);
    log_table.add("gripper", grip).add("action", labels);
    if (!run.first_states.empty()) add_world_states(log_table, run.first_states);
    ctx.set(log, std::move(log_table));
    ctx.set(trials, std::move(run.records));
  }
};

void register_execute_stage(Registry& r) { r.stage<ExecuteStage>(); }

}  // namespace pipeline::baxter
