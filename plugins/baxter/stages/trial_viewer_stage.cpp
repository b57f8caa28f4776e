#include "stages.h"

#include "trial_scene.h"

#include <pipe/scene_page.h>

namespace pipeline::baxter {

struct TrialViewerStage : Stage {
  TrialViewerStage()
      : Stage("baxter.trial_viewer",
              "Writes a replay page of baxter.execute's first trial (trial_viewer.html in the stage's artifact "
              "directory, linked from the run report; one self-contained file that opens from disk): the arm and "
              "gripper from the logged joints and finger opening, the lid where the simulated world had it, the "
              "wrist force as an arrow, the actions on a timeline, with play/pause and scrubbing.") {}
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "The arm the trial ran on (its forward kinematics).");
  Input<BottleWorld> world = input<BottleWorld>("world", "The world the trial ran in (the cap's size).");
  Input<TrialRecords> trials = input<TrialRecords>("trials", "baxter.execute's records; the first is replayed.");
  Input<Table> log = input<Table>("log", "baxter.execute's log of that trial, with the world's columns.");
  Output<Path> page = output<Path>("page", "The replay page.");

  void run(Context& ctx) const override {
    auto records = ctx.get(trials);
    if (records->trials.empty()) throw Error("input 'trials': no trials");
    const TrialRecord& first = records->trials.front();
    auto w = ctx.get(world);
    const scene::Scene s = trial_scene(*ctx.get(robot), w->bottle(first.bottle), *ctx.get(log), first);
    const auto file = ctx.artifacts() / "trial_viewer.html";
    scene::write_page(file, s);
    ctx.log().info("replay of {} trial 0 on {}: {} samples, {} actions -> {}", first.method, first.bottle, s.time.size(),
                   s.segments.size(), file.string());
    ctx.set(page, Path(file));
  }
};

void register_trial_viewer_stage(Registry& r) { r.stage<TrialViewerStage>(); }

}  // namespace pipeline::baxter
