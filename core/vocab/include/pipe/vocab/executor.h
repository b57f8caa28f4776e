// Execution backends: what runs a robot trajectory for a trial. The planners and the evaluation
// of the baxter plugin only talk to `Executor`; a backend (the simulated bottle world, a real
// Baxter over ROS, ...) is an `ExecutionBackend` value that makes one executor per trial, so a
// graph swaps the robot by connecting another backend to `baxter.execute`.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/register.h>
#include <pipe/vocab/robot.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// Baxter's seven arm joints s0, s1, e0, e1, w0, w1, w2, in radians.
using ArmJoints = Eigen::Matrix<double, 7, 1>;

// One reading per control step, as the original recorder wrote them (robot/*.csv):
// wrist force/torque, the gripper position in its own units, the action label.
struct SensorSample {
  double time = 0;
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();  // Fx Fy Fz Tx Ty Tz
  double gripper = 0;
  std::string label;
};

class PIPE_VOCAB_API Executor {
 public:
  virtual ~Executor();
  // Current measured joint positions and whether the gripper is commanded closed.
  virtual ArmJoints joints() const = 0;
  virtual bool gripper_closed() const = 0;
  // Where the tool should be to grasp the cap, as the robot perceives it (the original took it
  // from the right hand's frame; a perception error makes it differ from the truth).
  virtual Eigen::Isometry3d grasp_pose() const = 0;
  // Executes the trajectory (starting at joints()), appending one sample per step to log().
  virtual void run(const JointTrajectory& trajectory) = 0;
  // The robot's haptic observation, the papers' 7 numbers: Fx..Tz (N, N m) and the gripper reading
  // in the recordings' units (robot/*.csv: 12 open, about 100-140 closed on a cap).
  virtual Eigen::VectorXd observation() const = 0;
  virtual const std::vector<SensorSample>& log() const = 0;
  // Whether the lid is off. A real backend asks the operator (the original's verdict).
  virtual bool task_complete() const = 0;
  // Physical events so far ("grip slip", "missed cap", ...).
  virtual std::vector<std::string> events() const = 0;
};

// What a trial hands its backend.
struct ExecutionRequest {
  const RobotPrimitives* robot = nullptr;
  const BottleWorld* world = nullptr;
  std::string bottle;  // id in the world
  int trial = 0;
  ArmJoints start = ArmJoints::Zero();  // where a simulated arm starts (a real one is where it is)
  std::mt19937_64* rng = nullptr;       // the trial's generator, for backends that draw noise
  // The running stage's cancellation flag; a backend polls it while it moves the robot, stops
  // the robot and throws pipeline::Cancelled when it turns true.
  std::function<bool()> cancelled;
};

// Makes the executor of each trial. Interface value: lives in memory, has no codec.
struct PIPE_VOCAB_API ExecutionBackend : Value {
  PIPE_VALUE_TYPE("ExecutionBackend");
  ~ExecutionBackend() override;
  // A short description for logs ("ROS Baxter at http://...").
  virtual std::string describe() const = 0;
  // Throws pipeline::Error when the robot cannot be reached; never waits without a timeout.
  virtual std::unique_ptr<Executor> start_trial(const ExecutionRequest& request) const = 0;
};

}  // namespace v0
}  // namespace pipeline
