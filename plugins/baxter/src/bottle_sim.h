// The simulated bottle world, the default execution backend. The right hand holds the bottle
// still with its cap at a known place; the left arm's tool acts on the cap through the
// mechanics of its lock:
//  - push-and-twist: the thread turns only while the axial force on the lid exceeds the
//    threshold; otherwise the outer shell ratchets freely;
//  - pinch-and-twist: until the lugs clear (unlock_angle), the thread turns only while the
//    fingers squeeze the tabs, i.e. the closing axis lies within the tabs' angle and the squeeze
//    exceeds the threshold; the tabs lie at a random angle to the fingers in every trial;
//  - the axial force, the sideways pull and the torque on the cap share one friction limit
//    (2 contacts x friction x squeeze, an ellipse with the torque over the cap radius): the
//    fingers slip round or slide along the cap when their combination exceeds it;
//  - the lid is free after enough unscrewing, and comes off when pulled up.
// The arm is position-controlled and compliant: a tool displaced from where it holds the cap
// exerts stiffness x displacement. The squeeze is the gripper's commanded force (a pinch squeezes
// harder than a grasp). Noise comes from physical quantities drawn per trial (cap position
// error, tab angle, friction, thread torque, squeeze, lock thresholds) and the wrist sensor's own
// model; nothing draws a success. The right hand's hand-over of the bottle is drawn per attempt
// (world.failure): each failed grasp costs its time, and when all fail there is no bottle to open.
#pragma once

#include "executor.h"
#include "gripper_reading.h"
#include "kinematics.h"

#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/robot.h>

#include <random>

namespace pipeline::baxter {

// m the finger pads give on a cap: the gripper reads the opening of the compressed pads, so a
// cap diameter inferred from a closed reading adds it back.
constexpr double kPadCompression = 0.0005;

// The per-trial physical draw; `nominal` gives the mean values (no noise).
struct TrialPhysics {
  Eigen::Vector3d cap_error = Eigen::Vector3d::Zero();
  double tab_offset = 0;    // rad, the tabs' angle to the fingers' closing direction
  double squeeze_factor = 1;  // the trial's squeeze over the commanded force
  double friction = 0, thread_torque = 0, push_threshold = 0, pinch_threshold = 0;
  double arm_stiffness = 0;
  // The right hand's hand-over (world.failure): grasps that failed before one held the bottle,
  // and whether one did; without the bottle in the hand there is no cap to take hold of.
  int handover_failures = 0;
  bool bottle_in_hand = true;
  static TrialPhysics draw(const BottleWorld& world, const BottleSpec& bottle, std::mt19937_64* rng);
};

// What a replay of the trial shows of one control step (one per log() sample): the arm, the
// fingers and where the lid is.
struct WorldState {
  Joints q = Joints::Zero();
  double opening = 0;                                    // m between the finger pads
  Eigen::Vector3d lid_top = Eigen::Vector3d::Zero();     // m, base frame: the top centre of the cap
  double lid_angle = 0;                                  // rad the outer lid has turned about the base z
};

class SimulatedBottle final : public Executor {
 public:
  // rng == nullptr: nominal physics and a noiseless sensor.
  SimulatedBottle(const RobotPrimitives& robot, const BottleWorld& world, const std::string& bottle_id,
                  const Joints& start, std::mt19937_64* rng);

  Joints joints() const override { return q_; }
  bool gripper_closed() const override { return command_closed_; }
  Eigen::Isometry3d grasp_pose() const override;
  void run(const JointTrajectory& trajectory) override;
  Eigen::VectorXd observation() const override;
  const std::vector<SensorSample>& log() const override { return log_; }
  bool task_complete() const override { return lid_off_; }
  std::vector<std::string> events() const override { return events_; }

  // Inspection for tests and reports.
  double unscrewed() const { return unscrewed_; }  // rad of thread turned
  bool grasped() const { return grasped_; }
  double axial_force() const { return axial_force_; }
  double squeeze() const { return squeeze_command_ * trial_.squeeze_factor; }  // N
  const BottleSpec& bottle() const { return bottle_; }
  const TrialPhysics& physics() const { return trial_; }
  const std::vector<WorldState>& states() const { return states_; }  // one per log() sample

 private:
  // force: the commanded squeeze, N (0: keep the current one).
  void step(const Joints& q, bool close, double force, double dt, const std::string& label);
  void event(const std::string& what);
  // The failed hand-over grasps' time, spent before the left arm's first motion of the trial.
  void hand_over(const std::string& label);
  // joints_start: the joints moved in this step after a step without motion; moving: the joints
  // or the fingers moved in it (dt s long).
  Eigen::Matrix<double, 6, 1> sense(const Eigen::Isometry3d& tool, double speed, bool joints_start, bool moving, double dt,
                                    const Eigen::Matrix<double, 6, 1>& contact);
  // Adds to the wrench the arm holds (tool frame) what the wrist reads with it (sensor model);
  // arm_axial: the tool-frame z of the axial force the arm itself exerts on the cap (N).
  void read_contact(Eigen::Matrix<double, 6, 1>& contact, double arm_axial) const;
  Eigen::Vector3d grasp_position_;  // perceived grasp point, where the sensor model is linearised

  const RobotPrimitives& robot_;
  ArmModel arm_;
  BottleSpec bottle_;
  WorldPhysics world_;
  SensorModel sensor_;
  FailureModes failure_;
  TrialPhysics trial_;
  std::mt19937_64* rng_;
  Eigen::Vector3d cap_top_;  // true cap top centre

  Joints q_;
  double time_ = 0;
  bool command_closed_ = false;
  bool fingers_closing_ = false;  // the command the fingers act on: the latest, once the driver sent it
  double squeeze_command_;  // N, the gripper's commanded force
  double opening_;          // m
  double pad_stop_ = 0;     // m, this closure's deviation of where the pads stop on the cap
  bool grasped_ = false, closed_on_nothing_ = false;
  bool handed_over_ = false;
  double grasp_z_ = 0;      // tool z relative to the cap top when the fingers closed
  // Tool xy relative to the cap axis where the fingers hold it, at the tool roll `grasp_roll_`: the
  // fingers hold the cap at a point fixed in the tool frame, so it turns with the wrist.
  Eigen::Vector2d grasp_xy_ = Eigen::Vector2d::Zero();
  double grasp_roll_ = 0;
  Eigen::Vector2d held_xy() const;  // grasp_xy_ turned by the roll since
  double roll_ = 0;         // unwrapped tool roll about the base z
  double lid_angle_ = 0;    // outer lid angle about the base z
  double unscrewed_ = 0;
  double lid_lift_ = 0;
  bool lid_off_ = false, released_ = false, slipping_ = false;
  double held_torque_ = 0;  // torque wound up in the wrist while it holds a resisting lid
  double axial_force_ = 0;
  double arm_axial_ = 0;  // N of axial_force_ that the arm's deflection makes (less the chamfer's)
  Eigen::Matrix<double, 6, 1> released_wrench_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> bias_ = Eigen::Matrix<double, 6, 1>::Zero();  // the sensor's stiction-held bias
  Eigen::Matrix<double, 6, 1> motion_noise_ = Eigen::Matrix<double, 6, 1>::Zero();
  bool joints_moving_ = false;  // the last step moved the joints
  GripperReading gripper_reading_;
  Eigen::Vector3d last_tool_ = Eigen::Vector3d::Zero();
  std::vector<SensorSample> log_;
  std::vector<WorldState> states_;
  Eigen::Vector3d lid_top_;  // where the cap's top centre is: on the bottle, or in the fingers once off
  std::vector<std::string> events_;
};

}  // namespace pipeline::baxter
