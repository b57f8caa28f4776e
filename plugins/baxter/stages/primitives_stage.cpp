#include "stages.h"

#include "primitives.h"

namespace pipeline::baxter {

struct PrimitivesStage : Stage {
  PrimitivesStage()
      : Stage("baxter.primitives",
              "Baxter's left arm from a DH robot file (forward kinematics, joint limits, damped-least-squares IK) "
              "with its Robotiq parallel gripper, the mirroring paper's primitive dictionary a1..a10 (move "
              "+-x/+-y/+-z, rotate clockwise/counter-clockwise, open/close) and the compatibility paper's atomic "
              "actions (approach, grasp, push, pinch, twist, ungrasp, move, neutral, pull, ...) as motion steps "
              "that turn into joint trajectories.") {}
  Output<RobotPrimitives> robot = output<RobotPrimitives>("robot", "Arm, gripper, primitives and atomic actions.");
  Param<std::filesystem::path> robot_file =
      param("robot_file", std::filesystem::path(), "Robot description (DH table, limits), e.g. data/robots/baxter.yaml.").required().existing();
  Param<double> translation_step = param("translation_step", 0.01, "Distance of a move primitive.").range(0.001, 0.1).unit("m");
  Param<double> rotation_step = param("rotation_step", 0.7854, "Angle of a rotate primitive.").range(0.01, 3.0).unit("rad");
  Param<bool> turns_from_press = param(
      "turns_from_press", false,
      "a7/a8 press the held lid down by one translation step, turn, and lift the press again, as the original robot "
      "turned a pushed lid (set it as fem.simulate_primitives' turns_from_press is set).");
  Param<double> tool_offset = param("tool_offset", 0.142, "Flange to fingertip centre of the gripper.").range(0, 0.3).unit("m");
  Param<double> grip_force = param("grip_force", 100.0, "Grip force setting of the gripper (grasp, push).").range(20, 235).unit("N");
  Param<double> pinch_force =
      param("pinch_force", 235.0, "Fingertip squeeze of a pinch (the gripper's maximum by default).").range(20, 235).unit("N");
  // The recordings' closing speed: 195 units/s over the 97 closures of both days (README).
  Param<double> grip_speed =
      param("grip_speed", 0.068, "Closing and opening speed of the gripper (the recordings': 195 units/s).").range(0.02, 0.15).unit("m/s");
  Param<double> pause = param("pause", 2.0, "Pause after each atomic action (the original task manager's).").range(0, 10).unit("s");

  void run(Context& ctx) const override {
    PrimitiveOptions o;
    o.translation_step = ctx.param(translation_step);
    o.rotation_step = ctx.param(rotation_step);
    o.turns_from_press = ctx.param(turns_from_press);
    o.tool_offset = ctx.param(tool_offset);
    o.grip_force = ctx.param(grip_force);
    o.pinch_force = ctx.param(pinch_force);
    o.grip_speed = ctx.param(grip_speed);
    o.pause = ctx.param(pause);
    ctx.set(robot, make_baxter_primitives(ctx.param(robot_file), o));
  }
};

void register_primitives_stage(Registry& r) { r.stage<PrimitivesStage>(); }

}  // namespace pipeline::baxter
