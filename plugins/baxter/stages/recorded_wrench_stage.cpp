#include "stages.h"

#include "recorded_wrench.h"

namespace pipeline::baxter {

struct RecordedWrenchStage : Stage {
  RecordedWrenchStage()
      : Stage("baxter.recorded_wrench",
              "Reads the real Baxter executions (folders of recordings, one per day) and gives, per bottle, day and "
              "action, the wrist wrench's and gripper reading's mean and spread: the envelope baxter.execute draws "
              "its trials against (input 'recorded'). Files that do not name their bottle (robot_feb17/) get the "
              "bottle of the nearest closed gripper reading among those that do.") {}
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "The gripper's open reading (what counts as closed).");
  Param<std::vector<std::filesystem::path>> days =
      param("days", std::vector<std::filesystem::path>{}, "Folders of recordings, one per day; a folder naming its bottles first.")
          .required();
  Output<Table> stats = output<Table>(
      "stats", "One row per bottle, day and action: executions, samples, <channel>_mean and <channel>_sd of Fx..Tz (N, N m) "
               "and gripper (units).");

  void run(Context& ctx) const override {
    const auto actions = read_recorded_actions(ctx.param(days), ctx.get(robot)->gripper.reading_open);
    ctx.log().info("{} (bottle, day, action) cells from {} day folders", actions.size(), ctx.param(days).size());
    ctx.set(stats, recorded_actions_table(actions));
  }
};

void register_recorded_wrench_stage(Registry& r) { r.stage<RecordedWrenchStage>(); }

}  // namespace pipeline::baxter
