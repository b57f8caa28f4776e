// Executes atomic actions one at a time on an Executor, as the original task manager did:
// each action's trajectory starts from the robot's current pose, then a fixed pause. The arm
// server carries what one action leaves to the next: with early return, the rest of a motion
// still running when the action's sleeps ended.
#pragma once

#include "executor.h"
#include "trajectory_builder.h"

#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/robot.h>

#include <string>
#include <vector>

namespace pipeline::baxter {

struct ArmServer {
  ArmServerModes modes;
  JointTrajectory in_flight;         // the rest of the motion still running (early return), from time 0
  std::vector<std::string> refused;  // Cartesian paths that moved nothing: "<time> s: <action>: <why>"
};

// The arm server of the world's failure modes (world.failure).
ArmServerModes arm_server_modes(const FailureModes& failure);

// Runs one action (plus the pause after it). Throws pipeline::Error naming `where` for an unknown
// action, and Unreachable for an unreachable pose unless the server moves nothing for it.
void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where,
                ArmServer& server);
// The same with an ideal server: motions complete, a refused path throws.
void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where);

// Lets the motion still in flight finish (the robot is left alone after the last action).
void finish_motion(Executor& executor, ArmServer& server);

// Runs the actions in order until the task is complete, then lets the last motion finish;
// returns the actions executed.
std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where,
                                     ArmServer& server);
std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where);

}  // namespace pipeline::baxter
