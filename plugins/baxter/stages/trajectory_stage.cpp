#include "stages.h"

#include "bottle_sim.h"
#include "trajectory_builder.h"

#include <fmt/format.h>

namespace pipeline::baxter {

struct TrajectoryStage : Stage {
  TrajectoryStage()
      : Stage("baxter.trajectory",
              "Turns a plan of primitives or atomic actions into one joint trajectory: Cartesian moves through "
              "damped-least-squares IK, consecutive motions joined by a C2 cubic B-spline, stops where the gripper "
              "acts; a rotation that would pass the wrist's joint limit first returns the wrist to the natural pose "
              "(mirroring paper, 3.3). Starts at the natural pose and, by default, first approaches the cap.") {}
  Input<RobotPrimitives> robot = input<RobotPrimitives>("robot", "Arm and primitive dictionary.");
  Input<RobotPlan> plan = input<RobotPlan>("plan", "Primitive or action names.");
  Input<BottleWorld> world = input<BottleWorld>("world", "Where the cap is.");
  Output<JointTrajectory> trajectory = output<JointTrajectory>("trajectory", "Joint positions at 100 Hz with gripper command and labels.");
  Param<std::string> bottle = param("bottle", "mirroring/1", "Bottle id in the world (paper/number).");
  Param<bool> approach_first = param("approach_first", true, "Approach the cap before the plan (the paper's initial position).");

  void run(Context& ctx) const override {
    auto r = ctx.get(robot);
    auto w = ctx.get(world);
    auto p = ctx.get(plan);
    if (p->steps.empty()) throw Error("input 'plan': the plan is empty");
    SimulatedBottle nominal(*r, *w, ctx.param(bottle), Joints(r->arm.natural_pose), nullptr);
    TrajectoryBuilder b(*r, nominal.grasp_pose(), {Joints(r->arm.natural_pose), false}, w->physics.dt);
    if (ctx.param(approach_first)) b.add("approach", "approach");
    for (size_t i = 0; i < p->steps.size(); ++i)
      b.add(p->steps[i].action, fmt::format("input 'plan', step {}", i));
    for (const auto& e : b.events()) ctx.log().info("{}", e);
    ctx.set(trajectory, b.build());
  }
};

void register_trajectory_stage(Registry& r) { r.stage<TrajectoryStage>(); }

}  // namespace pipeline::baxter
