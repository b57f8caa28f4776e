#include "primitives.h"

#include "kinematics.h"

#include <pipe/error.h>
#include <pipe/yaml.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace pipeline::baxter {

namespace {

MotionStep translate(double x, double y, double z, double settle = 0) {
  MotionStep s;
  s.kind = MotionStep::Kind::Translate;
  s.translation = Eigen::Vector3d(x, y, z);
  s.seconds = settle;
  return s;
}
MotionStep rotate(double angle) {
  MotionStep s;
  s.kind = MotionStep::Kind::Rotate;
  s.angle = angle;
  return s;
}
MotionStep wrist_to(double angle, double settle) {
  MotionStep s;
  s.kind = MotionStep::Kind::WristTo;
  s.angle = angle;
  s.seconds = settle;
  return s;
}
MotionStep gripper(bool close, double settle, double force = 0) {
  MotionStep s;
  s.kind = MotionStep::Kind::Gripper;
  s.close = close;
  s.force = force;
  s.seconds = settle;
  return s;
}
MotionStep wait(double seconds) {
  MotionStep s;
  s.kind = MotionStep::Kind::Wait;
  s.seconds = seconds;
  return s;
}
MotionStep approach_cap() {
  MotionStep s;
  s.kind = MotionStep::Kind::ApproachCap;
  return s;
}

}  // namespace

std::vector<Primitive> mirroring_primitives(double d, double a, double gripper_seconds, bool turns_from_press) {
  auto turn = [&](double angle) {
    if (!turns_from_press) return std::vector<MotionStep>{rotate(angle)};
    return std::vector<MotionStep>{translate(0, 0, -d), rotate(angle), translate(0, 0, d)};
  };
  const std::string press = turns_from_press ? fmt::format("press {:g} cm, ", d * 100) : "";
  const std::string lift = turns_from_press ? ", lift the press" : "";
  return {
      {"a1", "move forward (+x of the robot base)", {translate(d, 0, 0)}},
      {"a2", "move backward (-x)", {translate(-d, 0, 0)}},
      {"a3", "move left (+y)", {translate(0, d, 0)}},
      {"a4", "move right (-y)", {translate(0, -d, 0)}},
      {"a5", "move up (+z)", {translate(0, 0, d)}},
      {"a6", "move down (-z)", {translate(0, 0, -d)}},
      {"a7", press + "rotate clockwise seen from above (tightens a right-hand thread)" + lift, turn(-a)},
      {"a8", press + "rotate counter-clockwise seen from above (loosens a right-hand thread)" + lift, turn(a)},
      {"a9", "open the gripper", {gripper(false, gripper_seconds)}},
      {"a10", "close the gripper", {gripper(true, gripper_seconds)}},
  };
}

std::vector<Primitive> atomic_actions(double pinch_force) {
  // Settle times are the original's effective (integer) sleeps; push/neutral/pull use the
  // effective wrist displacements -0.010, +0.010 and +0.090 m (notes, section 4). The original
  // sent pinch and grasp_right as the same command (notes, section 9.2); the papers treat pinch
  // as its own action, which a squeeze lock needs (IROS'17 discussion b), so here it squeezes
  // with its own force.
  return {
      {"approach", "open the gripper, go 7 cm above the cap, descend onto it", {gripper(false, 2), approach_cap(), wait(5)}},
      {"grasp_right", "close the gripper on the cap", {gripper(true, 2)}},
      {"pinch", "squeeze the cap's tabs with the pinch force", {gripper(true, 2, pinch_force)}},
      {"ungrasp_right", "open the gripper", {gripper(false, 2)}},
      {"unpinch", "open the gripper", {gripper(false, 2)}},
      {"push", "close the gripper, press the cap 1 cm down", {gripper(true, 2), translate(0, 0, -0.010)}},
      {"neutral", "release the press, open the gripper", {translate(0, 0, 0.010, 1), gripper(false, 2)}},
      // rotateWrist sleeps 1 s after sending the motion, then the action manager 6 s (notes
      // sections 2 and 4): with the 2 s pause the recorded twists and moves last 9.1 s (medians).
      {"twist", "turn the wrist roll w2 to -3.0 rad", {wrist_to(-3.0, 1 + 6)}},
      {"move", "turn the wrist roll w2 back to 0 rad", {wrist_to(0.0, 1 + 6)}},
      {"pull", "lift the cap 9 cm", {translate(0, 0, 0.090)}},
      {"grasp_left", "no robot behaviour (the original returns false)", {}},
      {"ungrasp_left", "no robot behaviour (the original returns false)", {}},
  };
}

double gripper_command_seconds(const GripperDescription& gripper) { return gripper.stroke / gripper.speed + 0.3; }

Eigen::VectorXd original_init_pose() {
  Eigen::VectorXd q(7);
  q << 0.96, -0.88, -0.91, 2.44, 1.297, -0.94, 0.04;
  return q;
}

RobotPrimitives make_baxter_primitives(const std::filesystem::path& robot_yaml, const PrimitiveOptions& o) {
  RobotPrimitives r;
  r.arm = read_arm_yaml(robot_yaml);
  r.arm.tool_offset = o.tool_offset;
  r.arm.natural_pose = o.natural_pose.size() ? o.natural_pose : original_init_pose();
  if (r.arm.natural_pose.size() != 7)
    throw Error(fmt::format("natural_pose has {} entries, the arm has 7 joints", r.arm.natural_pose.size()));
  ArmModel model(r.arm);
  if (!model.within_limits(r.arm.natural_pose))
    throw Error(fmt::format("natural_pose: joint {} is outside its limits",
                            r.arm.joint_names[static_cast<size_t>(model.violated_joint(r.arm.natural_pose))]));
  YAML::Node root = io::read_yaml(robot_yaml);
  r.gripper.name = "robotiq_2f85";
  if (const YAML::Node g = root["grippers"]["robotiq_2f85"]) {
    r.gripper.stroke = g["stroke"].as<double>();
    auto f = g["force_range"].as<std::vector<double>>();
    auto s = g["speed_range"].as<std::vector<double>>();
    if (f.size() != 2 || s.size() != 2) throw Error(fmt::format("{}: gripper ranges must have 2 entries", robot_yaml.string()));
    r.gripper.force_min = f[0];
    r.gripper.force_max = f[1];
    r.gripper.speed_min = s[0];
    r.gripper.speed_max = s[1];
  } else {
    throw Error(fmt::format("{}: missing grippers.robotiq_2f85", robot_yaml.string()));
  }
  if (o.grip_force < r.gripper.force_min || o.grip_force > r.gripper.force_max)
    throw Error(fmt::format("grip_force {} N is outside the gripper's range [{}, {}] N", o.grip_force,
                            r.gripper.force_min, r.gripper.force_max));
  if (o.grip_speed < r.gripper.speed_min || o.grip_speed > r.gripper.speed_max)
    throw Error(fmt::format("grip_speed {} m/s is outside the gripper's range [{}, {}] m/s", o.grip_speed,
                            r.gripper.speed_min, r.gripper.speed_max));
  if (o.pinch_force < r.gripper.force_min || o.pinch_force > r.gripper.force_max)
    throw Error(fmt::format("pinch_force {} N is outside the gripper's range [{}, {}] N", o.pinch_force,
                            r.gripper.force_min, r.gripper.force_max));
  r.gripper.force = o.grip_force;
  r.gripper.speed = o.grip_speed;
  r.pause = o.pause;
  r.primitives =
      mirroring_primitives(o.translation_step, o.rotation_step, gripper_command_seconds(r.gripper), o.turns_from_press);
  r.actions = atomic_actions(o.pinch_force);
  return r;
}

}  // namespace pipeline::baxter
