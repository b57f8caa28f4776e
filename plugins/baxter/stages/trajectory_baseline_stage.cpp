#include "stages.h"

#include "bottle_sim.h"
#include "trajectory_baseline.h"

namespace pipeline::baxter {

struct TrajectoryBaselineStage : Stage {
  TrajectoryBaselineStage()
      : Stage("baxter.trajectory_baseline",
              "The mirroring paper's baseline (section 4.4): the demonstrator's wrist trajectory from motion capture "
              "(relative to the lid) mapped directly to the end effector at the robot's cap, with no force "
              "information; the gripper closes where the hand is at the cap (or as a 'grip' column says).") {}
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "Arm and gripper.");
  Input<BottleWorld> world = input<BottleWorld>("world", "Where the cap is.");
  Input<Table> wrist = input<Table>("wrist", "Columns time (s), x, y, z (m, relative to the lid top), yaw (rad), optional grip.");
  Output<JointTrajectory> trajectory = output<JointTrajectory>("trajectory", "The mapped joint trajectory.");
  Param<std::string> bottle = param("bottle", "mirroring/1", "Bottle id in the world (paper/number).");

  void run(Context& ctx) const override {
    auto r = ctx.get(robot);
    auto w = ctx.get(world);
    SimulatedBottle nominal(*r, *w, ctx.param(bottle), Joints(r->arm.natural_pose), nullptr);
    const BottleSpec& b = nominal.bottle();
    ctx.set(trajectory, map_wrist_trajectory(*r, *ctx.get(wrist), nominal.grasp_pose(), b.cap_height, b.cap_diameter / 2,
                                             Joints(r->arm.natural_pose)));
  }
};

void register_trajectory_baseline_stage(Registry& r) { r.stage<TrajectoryBaselineStage>(); }

}  // namespace pipeline::baxter
