#include "stages.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("baxter", "0.1.0", [](pipe::Registry& r) {
  pipe::baxter::register_primitives_stage(r);
  pipe::baxter::register_world_stage(r);
  pipe::baxter::register_mirror_plan_stage(r);
  pipe::baxter::register_trajectory_stage(r);
  pipe::baxter::register_trajectory_baseline_stage(r);
  pipe::baxter::register_execute_stage(r);
  pipe::baxter::register_evaluate_stage(r);
})
