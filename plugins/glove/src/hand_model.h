// Kinematic hand model of the tactile glove (glove thesis, sec. 2.2; glove/hand.yaml).
//
// Frames. The wrist (palm) frame has its origin at the palm centre, x along the middle finger,
// z out of the palm (the palmar normal of the flat hand) and y = z x x, which points to the
// left of the right hand held palm up (towards the little finger). The glove's calibration pose
// is the flat hand with fingers extended: there every link's frame is aligned with the palm's.
//
// Fingers are 4-DoF chains (MCP abduction beta, MCP flexion theta1, PIP theta2, DIP theta3), the
// thumb a 3-DoF chain (CMC abduction beta, CMC flexion theta1, IP theta2), each link given by a
// row of Craig's (modified) D-H parameters, transform_{i-1,i} = RotX(alpha_{i-1}) TransX(a_{i-1})
// RotZ(theta_i) TransZ(d_i) (thesis eq. 2.1). Positive flexion curls a finger towards the palm.
#pragma once

#include <pipe/vocab/glove.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::glove {

struct DhRow {
  double alpha = 0;   // alpha_{i-1}, radians
  double a = 0;       // a_{i-1}, metres
  double theta = 0;   // theta_i offset added to the joint variable, radians
  double d = 0;       // d_i, metres
};

// Craig's modified D-H transform of one row with joint variable q (added to the row's theta).
Eigen::Isometry3d dh_transform(const DhRow& row, double q);

struct JointLimits {
  double min = 0, max = 0;  // radians
};

// One kinematic chain: a fixed base transform in the palm frame (the MCP / CMC location and
// the chain's heading), D-H rows, joint limits, and the phalanx lengths (the last one is the
// distal phalanx beyond the last joint).
struct Chain {
  std::string name;                 // "thumb", "index", ...
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  std::vector<DhRow> rows;          // one per joint
  std::vector<JointLimits> limits;  // one per joint
  std::vector<double> phalanges;    // lengths of the phalanges, proximal first
  std::vector<int> phalanx_joint;   // index of the joint at each phalanx's proximal end
  std::vector<int> links;           // GloveLayout::kLinks index of each phalanx
};

struct HandModel {
  double palm_width = 0, palm_length = 0, palm_height = 0;
  int grid_rows = 4, grid_cols = 4;
  double grid_size = 0;             // side of the palm sensor grid, metres
  std::vector<Chain> chains;        // thumb, index, middle, ring, pinky
  // Per force sensor (firmware order): the link it sits on (GloveLayout::kLinks), and its
  // centre and palmar normal in that link's D-H frame (the palm's own frame for the palm grid).
  std::array<int, GloveLayout::kForceSensors> sensor_link{};
  std::array<Eigen::Vector3d, GloveLayout::kForceSensors> sensor_offset{};
  std::array<Eigen::Vector3d, GloveLayout::kForceSensors> sensor_normal{};
};

// Reads glove/hand.yaml. The MCP offsets (d_x, d_y) of the D-H table are not in the file: the
// MCPs sit on the palm's distal edge at equal spacing, the thumb's CMC on the radial side (see
// the plugin README). Errors name the file and field.
HandModel load_hand_model(const std::filesystem::path& file);

// Joint vector layout (19): thumb beta, theta1, theta2; then index, middle, ring, pinky each
// beta, theta1, theta2, theta3. Clamps each angle to its limits.
Eigen::VectorXd clamp_joints(const HandModel& model, const Eigen::VectorXd& q);

// The relative orientation of every link against the calibration pose, in the palm frame:
// R_i = q_palm(t)^-1 q_i(t) q_i(0)^-1 q_palm(0) from global IMU quaternions (w x y z).
std::array<Eigen::Quaterniond, GloveLayout::kImus> relative_orientations(
    const Eigen::Ref<const Eigen::VectorXd>& imu_now, const Eigen::Ref<const Eigen::VectorXd>& imu_calibration);

// Joint angles (unclamped) from the links' relative orientations: each joint's flexion is the
// angle of the child phalanx's axis in its parent's flexion plane, the MCP abduction the heading
// of the proximal phalanx in the palm plane.
Eigen::VectorXd joint_angles(const HandModel& model, const std::array<Eigen::Quaterniond, GloveLayout::kImus>& rel);

struct HandPose {
  std::array<Eigen::Isometry3d, GloveLayout::kImus> links;  // each link's frame at its proximal joint
  Eigen::Matrix<double, GloveLayout::kForceSensors, 3> sensor_position;
  Eigen::Matrix<double, GloveLayout::kForceSensors, 3> sensor_normal;
  std::vector<Eigen::Vector3d> fingertips;                 // per chain, the distal phalanx tip
};

// Forward kinematics: poses of the links (orientation relative to the calibration pose, so the
// flat hand has identity rotations), sensor centres and palmar normals, in the palm frame.
HandPose forward_kinematics(const HandModel& model, const Eigen::VectorXd& q);

}  // namespace pipeline::glove

namespace pipeline::glove {

// The inverse of relative_orientations, for the simulated glove: global IMU quaternions (w x y
// z, 60 values) of a hand in joint configuration q whose palm has world orientation `palm`,
// with each IMU mounted on its link with rotation mounts[i] (the palm IMU's must be identity:
// it defines the palm frame).
Eigen::VectorXd imu_quaternions(const HandModel& model, const Eigen::VectorXd& q, const Eigen::Quaterniond& palm,
                                const std::array<Eigen::Quaterniond, GloveLayout::kImus>& mounts);

}  // namespace pipeline::glove
