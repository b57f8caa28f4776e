// Executes atomic actions one at a time on an Executor, as the original task manager did:
// each action's trajectory starts from the robot's current pose, then a fixed pause.
#pragma once

#include "executor.h"

#include <pipe/vocab/robot.h>

#include <string>
#include <vector>

namespace pipeline::baxter {

// Runs one action (plus the pause after it). Throws pipeline::Error naming `where` for an unknown
// action or an unreachable pose.
void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where);

// Runs the actions in order until the task is complete; returns the actions executed.
std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where);

}  // namespace pipeline::baxter
