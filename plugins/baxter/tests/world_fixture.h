// Shared set-up of the world tests: the Baxter primitives and the default world.
#pragma once

#include "action_runner.h"
#include "bottle_sim.h"
#include "ik.h"
#include "primitives.h"
#include "world_config.h"

#include "test_env.h"

#include <map>
#include <string>
#include <vector>

namespace pipeline::baxter {

inline const RobotPrimitives& test_robot() {
  static const RobotPrimitives r =
      make_baxter_primitives(pipe_test::shared_dir() / "data" / "robots" / "baxter.yaml", PrimitiveOptions{});
  return r;
}

inline const BottleWorld& test_world() {
  static const BottleWorld w = default_world();
  return w;
}

using Actions = std::vector<std::string>;

// The most frequent push sequence of the 65 human demonstrations.
inline const Actions kHumanPush{"approach", "push", "twist", "neutral", "move", "push", "twist", "neutral", "grasp_right", "pull"};
inline const Actions kPinchTwist{"approach", "pinch", "twist", "unpinch", "move", "grasp_right", "twist", "pull"};
inline const Actions kTwistWithoutPush{"approach", "grasp_right", "twist", "ungrasp_right", "move", "grasp_right", "twist", "pull"};

// The human sequence that opens each compatibility bottle (its mechanism's actions, IROS'17 VI-B).
inline const std::map<std::string, Actions>& human_sequences() {
  static const std::map<std::string, Actions> h{{"compatibility/1", kHumanPush},
                                                {"compatibility/2", kPinchTwist},
                                                {"compatibility/3", kHumanPush},
                                                {"compatibility/4", kHumanPush},
                                                {"compatibility/5", kTwistWithoutPush}};
  return h;
}

// The world without any source of execution failure (baxter.world failure_modes: false).
inline BottleWorld without_failure_modes() {
  BottleWorld w = test_world();
  switch_off_failure_modes(w);
  return w;
}

// In how many of `trials` the actions open the bottle, each trial drawn from the world's noise
// and run through the world's arm server.
inline int opened_in(const BottleWorld& w, const std::string& bottle, const Actions& actions, int trials, uint64_t seed) {
  const RobotPrimitives& robot = test_robot();
  std::mt19937_64 rng(seed);
  int opened = 0;
  for (int i = 0; i < trials; ++i) {
    SimulatedBottle sim(robot, w, bottle, Joints(robot.arm.natural_pose), &rng);
    ArmServer server;
    server.modes = arm_server_modes(w.failure);
    run_actions(robot, sim, actions, "test", server);
    opened += sim.task_complete();
  }
  return opened;
}

}  // namespace pipeline::baxter
