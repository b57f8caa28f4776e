// Turns primitives and atomic actions into one joint trajectory. Consecutive arm motions are
// joined into one cubic B-spline through their via points (C2 across the junction, so two
// primitives meet without a velocity or acceleration jump); the spline stops (zero velocity)
// wherever the arm has to hold still: gripper actions and waits. When a rotation would drive
// the wrist roll past its limit, the arm first returns that joint to the natural pose (mirroring
// paper, section 3.3), releasing and re-closing the gripper if it holds something so that the
// return does not undo the rotation. When a translation is refused because another joint is
// held at its limit, the arm first moves to the configuration nearest the natural pose that
// keeps the tool where it is (a self-motion of the redundant arm, so the grip stays), then
// retries the translation once.
#pragma once

#include "kinematics.h"

#include <pipe/vocab/robot.h>

#include <string>
#include <utility>
#include <vector>

namespace pipeline::baxter {

struct ArmState {
  ArmState() = default;
  ArmState(const Joints& q_, bool closed_, Eigen::MatrixXd in_flight_ = {})
      : q(q_), closed(closed_), in_flight(std::move(in_flight_)) {}
  Joints q = Joints::Zero();
  bool closed = false;  // gripper commanded closed
  // Early return: the rest of a motion still running from q when the previous action returned
  // (samples at the builder's dt from time 0; empty: the arm is still).
  Eigen::MatrixXd in_flight;
};

// How the original left-arm server carried out commands (notes/baxter-actions.md section 2);
// both false: every motion completes before the next command and a refused path is an error.
struct ArmServerModes {
  // A Cartesian path that cannot be followed to its end moves nothing (the original's status 0,
  // which nobody read); otherwise it throws Unreachable.
  bool cartesian_all_or_nothing = false;
  // Motion calls return when the trajectory is sent: the sleeps after them run while the arm
  // moves, and the next command is issued when they end, even during the motion.
  bool early_return = false;
};

class TrajectoryBuilder {
 public:
  // `grasp_pose`: where the tool must be to grasp the cap (used by ApproachCap).
  TrajectoryBuilder(const RobotPrimitives& robot, const Eigen::Isometry3d& grasp_pose, ArmState start,
                    double dt = 0.01, double velocity_scaling = 0.75, double acceleration_limit = 4.0);

  // Appends a primitive or atomic action by name; throws pipeline::Error naming `where` for an
  // unknown name or an unreachable pose.
  void add(const std::string& name, const std::string& where);
  void add(const Primitive& p, const std::string& label);
  void wait(double seconds, const std::string& label);
  // Moves in joint space to q (e.g. the start of a recorded trajectory).
  void move_to(const Joints& q, const std::string& label);
  // Follows Cartesian tool poses in order (via points of one spline), with the gripper command.
  void follow(const std::vector<Eigen::Isometry3d>& poses, const std::vector<double>& times,
              const std::vector<bool>& closed, const std::string& label, const std::string& where);

  void set_modes(const ArmServerModes& modes) { modes_ = modes; }
  const ArmState& state() const { return state_; }
  double duration() const;
  // When the last command's sleeps end: the action's end as the task manager sees it (before
  // duration() when early return leaves the arm moving).
  double command_time() const { return command_; }
  // Paths that moved nothing (cartesian_all_or_nothing), with the reason, in order.
  const std::vector<std::string>& refused() const { return refused_; }
  // Events such as joint-limit returns, in order.
  const std::vector<std::string>& events() const { return events_; }
  JointTrajectory build() const;

 private:
  struct Piece {
    std::vector<double> times;  // absolute, increasing
    std::vector<Joints> via;    // one per time
    bool moving = false;        // part of a spline block
    std::string label;
  };
  struct GripperEvent {
    double time;
    bool close;
    double force;  // N
  };
  void hold(double seconds, const std::string& label);
  void motion(const std::vector<Joints>& via, const std::string& label);
  // force: the squeeze when closing, N (0: keep the squeeze the gripper has).
  void command_gripper(bool close, double settle, const std::string& label, double force);
  void rotate_wrist_to(double target, double settle, const std::string& label);
  void return_to_natural(const std::string& label);
  // The self-motion towards the natural pose for a joint held at its limit; false (nothing
  // added) when no continuous self-motion reaches a different configuration.
  bool reconfigure_towards_natural(int joint, const std::string& label);
  double segment_time(const Joints& a, const Joints& b) const;
  // Our own compound moves (joint-limit returns) wait for the arm, as one blocking call would.
  void synchronise();
  // A Cartesian path to `target`, or empty when it moved nothing (cartesian_all_or_nothing).
  std::vector<Joints> cartesian(const Eigen::Isometry3d& target, const std::string& what, const std::string& label,
                                bool reconfigure);

  const RobotPrimitives& robot_;
  ArmModel arm_;
  Eigen::Isometry3d grasp_pose_;
  ArmState state_;
  double dt_, scaling_, acceleration_limit_;  // s, fraction of the velocity limits, rad/s^2
  double now_ = 0;      // s, when the arm has done what it was sent
  double command_ = 0;  // s, the command clock (= now_ unless early return leaves the arm moving)
  ArmServerModes modes_;
  Eigen::MatrixXd in_flight_;
  std::vector<std::string> refused_;
  std::vector<Piece> pieces_;
  std::vector<GripperEvent> gripper_;
  bool initial_closed_;
  double close_force_ = 0;  // N, of the last closing command (0: none yet); a return to the natural pose re-closes with it
  std::vector<std::string> events_;
};

}  // namespace pipeline::baxter
