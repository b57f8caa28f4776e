// What runs a robot trajectory: the simulated bottle world here, a real Baxter later. The
// planners and the evaluation only talk to this interface.
#pragma once

#include "kinematics.h"

#include <pipe/vocab/robot.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline::baxter {

// One reading per control step, as the original recorder wrote them (robot/*.csv):
// wrist force/torque, the gripper position in its own units, the action label.
struct SensorSample {
  double time = 0;
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();  // Fx Fy Fz Tx Ty Tz
  double gripper = 0;
  std::string label;
};

class Executor {
 public:
  virtual ~Executor();
  // Current measured joint positions and whether the gripper is commanded closed.
  virtual Joints joints() const = 0;
  virtual bool gripper_closed() const = 0;
  // Where the tool should be to grasp the cap, as the robot perceives it (the original took it
  // from the right hand's frame; a perception error makes it differ from the truth).
  virtual Eigen::Isometry3d grasp_pose() const = 0;
  // Executes the trajectory (starting at joints()), appending one sample per step to log().
  virtual void run(const JointTrajectory& trajectory) = 0;
  // The robot's haptic observation (Fx..Tz, gripper / 255), the papers' 7 numbers.
  virtual Eigen::VectorXd observation() const = 0;
  virtual const std::vector<SensorSample>& log() const = 0;
  // Whether the lid is off. A real backend asks the operator (the original's verdict).
  virtual bool task_complete() const = 0;
  // Physical events so far ("grip slip", "missed cap", ...).
  virtual std::vector<std::string> events() const = 0;
};

}  // namespace pipeline::baxter
