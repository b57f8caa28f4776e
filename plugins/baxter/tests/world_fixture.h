// Shared set-up of the world tests: the Baxter primitives and the default world.
#pragma once

#include "ik.h"
#include "primitives.h"
#include "world_config.h"

#include "test_env.h"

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

}  // namespace pipeline::baxter
