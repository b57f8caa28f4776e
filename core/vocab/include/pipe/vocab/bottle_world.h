// A simulated bottle-opening world: the bottles of the papers with their lock mechanics, the
// physical parameters the noise of an execution comes from, and the wrist sensor model.
// Each bottle carries the paper and number it has there, so every table uses its paper's
// numbering (the mirroring paper numbers its three bottles on its own).
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

enum class LockType { None, PushAndTwist, PinchAndTwist };
const char* lock_type_name(LockType lock);
LockType lock_type_from_name(const std::string& name);  // throws pipeline::Error

struct BottleSpec {
  std::string paper;       // "compatibility" or "mirroring"
  int number = 0;          // the bottle's number in that paper
  std::string description;
  std::string recording;   // the real bottle of robot/*.csv its cap matches, or ""
  LockType lock = LockType::None;
  double cap_diameter = 0.05;    // m
  double cap_height = 0.02;      // m
  double push_threshold = 0;     // N axial force that engages the inner cap (push-and-twist)
  double pinch_threshold = 0;    // N squeeze on the tabs that releases the lock (pinch-and-twist)
  double tab_half_width = 0;     // rad: the fingers act on the tabs within this angle
  double unlock_angle = 0;       // rad the thread turns squeezed before the pinch lock's lugs clear
  double lid_stiffness = 2000;   // N/m axial spring of the lid
  double lid_travel = 0.003;     // m the lid moves down under a push before it bottoms out
  double thread_torque = 0.3;    // N m to turn the thread
  double release_angle = 3.0;    // rad of unscrewing after which the lid is free
  double retention_force = 2.0;  // N a free lid still needs to come off
  double friction = 0.6;         // finger-cap friction coefficient
  double taper = 0.015;          // axial over radial force of the fingers on the cap's chamfer
  std::string id() const { return paper + "/" + std::to_string(number); }
};

// Sources of execution noise, as physical quantities (no success probabilities).
struct WorldPhysics {
  double dt = 0.01;                   // s, simulation and sensor step (the recordings are 100 Hz)
  double arm_stiffness = 600;         // N/m, Cartesian stiffness of the compliant arm at the tool
  double pose_error = 0.003;          // m, std of the cap position error after the approach
  double friction_spread = 0.15;      // relative std of the finger-cap friction per trial
  double torque_spread = 0.15;        // relative std of the thread torque per trial
  double grip_force_spread = 0.10;    // relative std of the grip force per trial
  double threshold_spread = 0.10;     // relative std of the lock thresholds per trial
  double stiffness_spread = 0.20;     // relative std of the arm stiffness per trial
  double tab_angle_range = 3.14159265358979;  // rad, the tabs' angle to the fingers is uniform over it
  Eigen::Vector3d cap_position = Eigen::Vector3d(0.60, 0.29, 0.10);  // cap top centre, robot base
  double grasp_yaw = 0;               // rad about the base z of the fingers' closing direction
  double ratchet_torque = 0.5;        // N m of a push lid's outer shell turning freely
};

// The original system's ways of failing that are not physical noise (notes/baxter-actions.md
// sections 2 and 4), each switchable on its own; the baxter plugin documents each value's source.
struct FailureModes {
  // The right hand's hand-over grasp of the bottle: up to `handover_attempts` grasps, each failing
  // with probability `handover_failure` and costing `handover_attempt_time` s; after the last
  // failure the trial goes on without a bottle in the hand (the original returned silently).
  bool handover = true;
  double handover_failure = 0.40;
  int handover_attempts = 5;
  double handover_attempt_time = 6.0;  // s
  // A Cartesian path that cannot be followed to its end moves nothing and the action still
  // counts as done (the original's status 0, ignored by the manager); false: the robot refuses
  // the motion and the trial ends there.
  bool cartesian_all_or_nothing = true;
  // Left-arm motion calls return when the trajectory is sent: the sleeps after them run during
  // the motion, and the next command is issued when they end, even if the arm still moves.
  bool early_return = true;
};

// The wrist wrench reading: the estimate's offset, a payload mismatch of the gravity
// compensation (so the reading depends on the wrist orientation), friction of moving joints,
// the contact wrench, a bias that joint stiction holds while the arm is still and that changes
// as it moves, a disturbance while it moves, and white noise on every sample. The gripper's reading is its status message,
// refreshed at its own rate and late after a command.
struct SensorModel {
  Eigen::Matrix<double, 6, 1> offset = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d payload_lever = Eigen::Vector3d::Zero();  // m, payload centre in the tool frame
  double payload_error = 0;    // kg the gravity compensation gets wrong
  Eigen::Matrix<double, 6, 1> motion_gain = Eigen::Matrix<double, 6, 1>::Zero();  // per unit tool speed
  Eigen::Vector3d base_bias = Eigen::Vector3d::Zero();  // N, a force error fixed in the base frame
  Eigen::Matrix<double, 6, 1> height_gain = Eigen::Matrix<double, 6, 1>::Zero();  // per m of tool height above the cap
  // The held cap's wrench as the wrist reads it: lateral force that comes with the axial force the
  // arm presses or lifts the cap with, force that comes with the wrist's wound-up torque about the
  // tool axis, and the lever along the tool axis below the wrench's reference point at which
  // lateral contact forces act (their Tx, Ty).
  Eigen::Vector2d axial_coupling = Eigen::Vector2d::Zero();   // N (tool x, y) per N of the arm's axial force
  Eigen::Vector3d torque_coupling = Eigen::Vector3d::Zero();  // N (tool x, y, z) per N m of wound-up Tz
  double contact_lever = 0;                                   // m
  Eigen::Matrix<double, 6, 1> white_noise = Eigen::Matrix<double, 6, 1>::Zero();  // std of each sample's own noise
  Eigen::Matrix<double, 6, 1> bias = Eigen::Matrix<double, 6, 1>::Zero();  // stationary std of the stiction-held bias
  // The correlation of the bias before and after each start of the joints' motion: it steps when
  // they break away from stiction and then holds, however far they travel.
  double bias_start_correlation = 1;
  // A disturbance of the moving arm: an AR(1) in time while the joints or the fingers move, dying
  // away (with the same time) once they stop.
  Eigen::Matrix<double, 6, 1> motion_noise = Eigen::Matrix<double, 6, 1>::Zero();  // stationary std
  double motion_noise_time = 1;     // s, its correlation time
  double gripper_spread = 0;        // m, std of where the pads stop on a cap, drawn per closure
  double gripper_period = 0;        // s between two gripper readings (0: every step)
  double gripper_delay_min = 0;     // s, a gripper command shows in the reading after a delay
  double gripper_delay_max = 0;     //    drawn uniformly in [min, max] per command
  double gripper_status_lead = 0;   // s the fingers have moved when the first status showing a command is read
};

struct PIPE_VOCAB_API BottleWorld : Value {
  PIPE_VALUE_TYPE("BottleWorld");
  ~BottleWorld() override;
  std::vector<BottleSpec> bottles;
  WorldPhysics physics;
  SensorModel sensor;
  FailureModes failure;
  // The bottle with this id ("compatibility/2"); throws pipeline::Error listing the ids.
  const BottleSpec& bottle(const std::string& id) const;
};

// Reads and writes the JSON form of the codec; errors name the file and field.
PIPE_VOCAB_API std::shared_ptr<const BottleWorld> read_bottle_world(const std::filesystem::path& path);
PIPE_VOCAB_API void write_bottle_world(const BottleWorld& world, const std::filesystem::path& path);

}  // namespace v0
}  // namespace pipeline
