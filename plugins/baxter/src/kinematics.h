// Forward kinematics, Jacobian and joint limits of a serial arm given by a standard
// Denavit-Hartenberg table (baxter.yaml: Ju, Yang and Ma's model of Baxter's 7-DoF arm).
#pragma once

#include <pipe/vocab/robot.h>

#include <Eigen/Geometry>

#include <filesystem>

namespace pipeline::baxter {

using Joints = Eigen::Matrix<double, 7, 1>;
using Jacobian = Eigen::Matrix<double, 6, 7>;

// Reads baxter.yaml (dh, joint_limits, joint_velocity_limits, grippers). The mount transform,
// tool offset and natural pose are not in that file and come from the caller.
ArmDescription read_arm_yaml(const std::filesystem::path& path);

// Left-arm mount of the Baxter URDF (torso -> left_arm_mount -> s0 joint frame).
Eigen::Matrix4d baxter_left_mount();

class ArmModel {
 public:
  explicit ArmModel(ArmDescription description);

  // The flange frame (DH frame 7) and the tool point frame, in the robot base frame.
  Eigen::Isometry3d flange(const Joints& q) const;
  Eigen::Isometry3d tool(const Joints& q) const;
  // All frames 0..7 in the base frame (frame 0 = the DH base).
  std::array<Eigen::Isometry3d, 8> frames(const Joints& q) const;
  // Geometric Jacobian of the tool point: rows 0-2 linear, 3-5 angular velocity, base frame.
  Jacobian jacobian(const Joints& q) const;

  bool within_limits(const Joints& q, double margin = 0) const;
  Joints clamp(const Joints& q) const;
  // Index of the first joint outside its limits (by more than `margin` inside), or -1.
  int violated_joint(const Joints& q, double margin = 0) const;

  const ArmDescription& description() const { return d_; }
  Joints lower() const { return d_.lower; }
  Joints upper() const { return d_.upper; }
  Joints natural_pose() const { return d_.natural_pose; }

 private:
  ArmDescription d_;
  Eigen::Isometry3d base_;
};

}  // namespace pipeline::baxter
