#include "stages.h"

#include "world_config.h"

#include <pipe/io.h>

namespace pipeline::baxter {

struct WorldStage : Stage {
  WorldStage()
      : Stage("baxter.world",
              "The simulated bottle world: the compatibility paper's five bottles (1, 3, 4 push-and-twist, 2 "
              "pinch-and-twist, 5 no lock; bottle 1 needs two turns) and the mirroring paper's three (its own "
              "numbering: 1 the demonstrated push bottle, 2 another push bottle, 3 no lock), their lock mechanics, the "
              "physical sources of execution noise and the wrist sensor model. A world file in this type's JSON "
              "form replaces the defaults; the noise parameters below apply on top.") {}
  Output<BottleWorld> world = output<BottleWorld>("world", "Bottles, physics and sensor model.");
  Param<std::string> config = param("config", "", "Optional BottleWorld JSON file replacing the default bottles.");
  Param<double> arm_stiffness = param("arm_stiffness", 450.0, "Cartesian stiffness of the arm at the tool.").range(50, 20000).unit("N/m");
  Param<double> pose_error = param("pose_error", 0.003, "Std of the cap position error.").range(0, 0.05).unit("m");
  Param<double> friction_spread = param("friction_spread", 0.15, "Relative std of finger-cap friction.").range(0, 1);
  Param<double> torque_spread = param("torque_spread", 0.15, "Relative std of the thread torque.").range(0, 1);
  Param<double> grip_force_spread = param("grip_force_spread", 0.10, "Relative std of the squeeze about the commanded force.").range(0, 1);
  Param<double> threshold_spread = param("threshold_spread", 0.10, "Relative std of the lock thresholds.").range(0, 1);
  Param<double> stiffness_spread = param("stiffness_spread", 0.20, "Relative std of the arm stiffness.").range(0, 1);
  // The right hand closes on the bottle wherever it stands (notes/baxter-actions.md section 4), so
  // a squeeze cap's tabs face any direction: uniform over the half turn (two opposite tabs).
  Param<double> tab_angle_range =
      param("tab_angle_range", M_PI, "Range of the squeeze cap's tab angle to the fingers, uniform per trial.").range(0, M_PI).unit("rad");
  // The original's approach (notes section 4): grasp, wait for the hand's status, retry up to five
  // times, then carry on silently. The per-grasp failure is read from the approach durations of
  // all 41 recorded executions (robot/ and robot_feb17/): 29 lie within 22.0-25.5 s, the others
  // 4-22 s longer; counting the excess in whole attempts of 6 s (2 + 2 + 2 s of sleeps, notes
  // section 4, rounded) gives 27 failed of 68 grasps (README). An inference: nothing else in the
  // approach waits that long.
  Param<bool> handover = param("handover", true, "The right hand's hand-over grasp of the bottle can fail (retried).");
  Param<double> handover_failure =
      param("handover_failure", 0.40, "Probability that one hand-over grasp fails (27 of 68 in the recordings).").range(0, 1);
  Param<int64_t> handover_attempts =
      param("handover_attempts", int64_t{5}, "Hand-over grasps before the approach goes on without the bottle (the original's 5).").range(1, 100);
  Param<double> handover_attempt_time =
      param("handover_attempt_time", 6.0, "Time one failed hand-over grasp costs (the original's 2 + 2 + 2 s of sleeps).").range(0, 60).unit("s");
  // notes section 2: computeCartesianPath is accepted only at fraction 1.0, otherwise nothing moves.
  Param<bool> cartesian_all_or_nothing = param(
      "cartesian_all_or_nothing", true,
      "A Cartesian path that cannot be followed to its end moves nothing and the trial goes on (the original); false: the "
      "robot refuses the motion and the trial ends.");
  // notes section 2: the left controller's wait is cleared by the joint-state subscriber.
  Param<bool> early_return = param("early_return", true,
                                   "Left-arm motion calls return when the trajectory is sent: the sleeps after them run during "
                                   "the motion, the next command comes when they end.");
  Param<bool> failure_modes = param("failure_modes", true,
                                    "false: every source of execution failure above is off (no pose error, no spreads, no "
                                    "hand-over failure, an ideal arm server), so that a failure can be told from the "
                                    "mechanics of the action sequence.");

  void run(Context& ctx) const override {
    BottleWorld w = default_world();
    const std::string file = ctx.param(config);
    if (!file.empty()) {
      auto read = read_bottle_world(file);
      w = *read;
    }
    w.physics.arm_stiffness = ctx.param(arm_stiffness);
    w.physics.pose_error = ctx.param(pose_error);
    w.physics.friction_spread = ctx.param(friction_spread);
    w.physics.torque_spread = ctx.param(torque_spread);
    w.physics.grip_force_spread = ctx.param(grip_force_spread);
    w.physics.threshold_spread = ctx.param(threshold_spread);
    w.physics.stiffness_spread = ctx.param(stiffness_spread);
    w.physics.tab_angle_range = ctx.param(tab_angle_range);
    w.failure.handover = ctx.param(handover);
    w.failure.handover_failure = ctx.param(handover_failure);
    w.failure.handover_attempts = static_cast<int>(ctx.param(handover_attempts));
    w.failure.handover_attempt_time = ctx.param(handover_attempt_time);
    w.failure.cartesian_all_or_nothing = ctx.param(cartesian_all_or_nothing);
    w.failure.early_return = ctx.param(early_return);
    if (!ctx.param(failure_modes)) switch_off_failure_modes(w);
    validate_world(w);
    ctx.set(world, std::move(w));
  }
};

void register_world_stage(Registry& r) { r.stage<WorldStage>(); }

}  // namespace pipeline::baxter
