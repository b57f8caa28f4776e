#include "action_runner.h"

#include <fmt/format.h>

namespace pipeline::baxter {

namespace {

// Samples [from, to) of a trajectory, timed from the first.
JointTrajectory slice(const JointTrajectory& t, Eigen::Index from, Eigen::Index to) {
  JointTrajectory h;
  const Eigen::Index n = to - from;
  h.joint_names = t.joint_names;
  h.time = t.time.segment(from, n).array() - t.time[from];
  h.positions = t.positions.middleRows(from, n);
  h.gripper = t.gripper.segment(from, n);
  h.gripper_force = t.gripper_force.segment(from, n);
  h.labels.assign(t.labels.begin() + from, t.labels.begin() + to);
  return h;
}

}  // namespace

ArmServerModes arm_server_modes(const FailureModes& failure) {
  ArmServerModes m;
  m.cartesian_all_or_nothing = failure.cartesian_all_or_nothing;
  m.early_return = failure.early_return;
  return m;
}

void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where,
                ArmServer& server) {
  TrajectoryBuilder builder(robot, executor.grasp_pose(),
                            {executor.joints(), executor.gripper_closed(), server.in_flight.positions});
  builder.set_modes(server.modes);
  builder.add(action, where);
  builder.wait(robot.pause, action);
  const double start = executor.log().empty() ? 0.0 : executor.log().back().time;
  for (const auto& why : builder.refused()) server.refused.push_back(fmt::format("{:.2f} s: {}: {}", start, action, why));
  const JointTrajectory t = builder.build();
  // The next action starts when this one's sleeps end; the rest of its motion runs into it.
  Eigen::Index end = 0;
  while (end < t.samples() && t.time[end] <= builder.command_time() + 1e-9) ++end;
  const bool moving = end > 0 && end < t.samples() &&
                      (t.positions.bottomRows(t.samples() - end).rowwise() - t.positions.row(end - 1)).cwiseAbs().maxCoeff() > 1e-9;
  if (server.modes.early_return && moving) {
    executor.run(slice(t, 0, end));
    server.in_flight = slice(t, end - 1, t.samples());  // from the joints the robot is at
  } else {
    executor.run(t);
    server.in_flight = JointTrajectory();
  }
}

void run_action(const RobotPrimitives& robot, Executor& executor, const std::string& action, const std::string& where) {
  ArmServer ideal;
  run_action(robot, executor, action, where, ideal);
}

void finish_motion(Executor& executor, ArmServer& server) {
  if (server.in_flight.samples() == 0) return;
  const JointTrajectory rest = std::move(server.in_flight);
  server.in_flight = JointTrajectory();
  executor.run(rest);
}

std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where,
                                     ArmServer& server) {
  std::vector<std::string> done;
  for (size_t i = 0; i < actions.size() && !executor.task_complete(); ++i) {
    run_action(robot, executor, actions[i], fmt::format("{}, action {} ({})", where, i, actions[i]), server);
    done.push_back(actions[i]);
  }
  finish_motion(executor, server);
  return done;
}

std::vector<std::string> run_actions(const RobotPrimitives& robot, Executor& executor,
                                     const std::vector<std::string>& actions, const std::string& where) {
  ArmServer ideal;
  return run_actions(robot, executor, actions, where, ideal);
}

}  // namespace pipeline::baxter
