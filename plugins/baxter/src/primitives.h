// The robot's vocabulary: the mirroring paper's ten primitives (section 3.3, Fig. 8: a1 forward,
// a2 backward, a3 left, a4 right, a5 up, a6 down, a7 clockwise, a8 counter-clockwise, a9 open,
// a10 close) and the compatibility paper's atomic actions as the original system executed them
// (notes/baxter-actions.md section 4, with the effective wrist displacements of push, neutral
// and pull), all as MotionStep lists.
#pragma once

#include <pipe/vocab/robot.h>

#include <filesystem>

namespace pipeline::baxter {

struct PrimitiveOptions {
  double translation_step = 0.01;  // m per move primitive
  double rotation_step = 0.7854;   // rad per rotate primitive
  // A turn presses by one translation step, turns, and lifts the press again (mirroring_primitives).
  bool turns_from_press = false;
  double tool_offset = 0.142;      // m, flange -> fingertip centre of the Robotiq gripper
  double grip_force = 100;         // N, the grasp's squeeze
  // N, the pinch's fingertip squeeze on a squeeze lock's tabs: the Robotiq 2F-85's maximum
  // (robots/baxter.yaml force_range), since the tabs' spring is not known to the robot.
  double pinch_force = 235;
  // m/s: the recordings' fingers close at 195 units/s (median of the 97 closures of both days,
  // interquartile 193-198) and open at 193 (57 openings), at 85 mm / 243 units (README).
  double grip_speed = 0.068;
  double pause = 2.0;              // s between atomic actions
  Eigen::VectorXd natural_pose;    // empty: the original init pose of the left arm
};

RobotPrimitives make_baxter_primitives(const std::filesystem::path& robot_yaml, const PrimitiveOptions& options);

// s a gripper command takes at most: a full stroke at the gripper's speed, after the command's
// latest start (0.30 s: the default world's gripper_delay_max and status period, gripper_reading).
double gripper_command_seconds(const GripperDescription& gripper);

// With `turns_from_press`, a7 and a8 press the held lid down by one translation step, turn, and
// lift the press again: the original robot's twist follows its push (1 cm, notes section 4) with
// no neutral between, so it turns a pressed lid, and the fem plugin's turns_from_press simulates
// the same. Lifting after the turn keeps every turn the same press whatever came before it: the
// wrist's joint-limit return re-grasps the cap where the tool stands, and a turn that only held
// an earlier press would turn that new grasp unpressed.
std::vector<Primitive> mirroring_primitives(double translation_step, double rotation_step, double gripper_seconds,
                                            bool turns_from_press = false);
std::vector<Primitive> atomic_actions(double pinch_force);

// The left-arm init pose of the original arm server (s0 .. w2, rad).
Eigen::VectorXd original_init_pose();

}  // namespace pipeline::baxter
