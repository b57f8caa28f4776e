#include "action_runner.h"

#include "trajectory_builder.h"

#include <fmt/format.h>

namespace pipeline::baxter {

void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where) {
  TrajectoryBuilder builder(robot, executor.grasp_pose(), {executor.joints(), executor.gripper_closed()});
  builder.add(action, where);
  builder.wait(robot.pause, action);
  executor.run(builder.build());
}

std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where) {
  std::vector<std::string> done;
  for (size_t i = 0; i < actions.size() && !executor.task_complete(); ++i) {
    run_action(robot, executor, actions[i], fmt::format("{}, action {} ({})", where, i, actions[i]));
    done.push_back(actions[i]);
  }
  return done;
}

}  // namespace pipeline::baxter
