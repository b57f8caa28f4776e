#include "trajectory_baseline.h"

#include "ik.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::baxter {

JointTrajectory map_wrist_trajectory(const RobotPrimitives& robot, const Table& wrist, const Eigen::Isometry3d& grasp_pose,
                                     double cap_height, double cap_radius, const Joints& start) {
  for (const char* c : {"time", "x", "y", "z", "yaw"})
    if (!wrist.has(c)) throw Error(fmt::format("input 'wrist': missing column '{}'", c));
  const auto& t = wrist.numbers("time");
  const auto &x = wrist.numbers("x"), &y = wrist.numbers("y"), &z = wrist.numbers("z"), &yaw = wrist.numbers("yaw");
  const std::vector<double>* grip = wrist.has("grip") ? &wrist.numbers("grip") : nullptr;
  if (t.size() < 2) throw Error("input 'wrist': needs at least two samples");
  for (size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) throw Error(fmt::format("input 'wrist': row {}: time does not increase", i + 1));
  // The cap top centre in the robot base, from the grasp pose (mid height of the cap).
  const Eigen::Vector3d cap_top = grasp_pose.translation() + Eigen::Vector3d(0, 0, cap_height / 2);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> times;
  std::vector<bool> closed;
  for (size_t i = 0; i < t.size(); ++i) {
    Eigen::Isometry3d p = grasp_pose;
    p.linear() = Eigen::AngleAxisd(yaw[i], Eigen::Vector3d::UnitZ()).toRotationMatrix() * grasp_pose.linear();
    p.translation() = cap_top + Eigen::Vector3d(x[i], y[i], z[i]);
    poses.push_back(p);
    times.push_back(t[i]);
    const bool at_cap = std::hypot(x[i], y[i]) < cap_radius && z[i] <= 0.002 && z[i] >= -cap_height;
    closed.push_back(grip ? (*grip)[i] > 0.5 : at_cap);
  }
  TrajectoryBuilder b(robot, grasp_pose, {start, false});
  ArmModel arm(robot.arm);
  IkOptions o;
  o.max_iterations = 1000;
  IkResult first = solve_ik(arm, poses.front(), robot.arm.natural_pose, o);
  if (!first.converged) throw Error("input 'wrist': row 1: the first wrist pose is unreachable for the robot");
  b.move_to(first.q, "trajectory");
  b.follow(poses, times, closed, "trajectory", "input 'wrist'");
  b.wait(robot.pause, "trajectory");
  return b.build();
}

}  // namespace pipeline::baxter
