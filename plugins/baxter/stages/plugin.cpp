#include "stages.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("baxter", "0.1.0", [](pipeline::Registry& r) {
  pipeline::baxter::register_primitives_stage(r);
  pipeline::baxter::register_world_stage(r);
  pipeline::baxter::register_mirror_plan_stage(r);
  pipeline::baxter::register_trajectory_stage(r);
  pipeline::baxter::register_trajectory_baseline_stage(r);
  pipeline::baxter::register_execute_stage(r);
  pipeline::baxter::register_evaluate_stage(r);
  pipeline::baxter::register_trial_viewer_stage(r);
  pipeline::baxter::register_recorded_wrench_stage(r);
})
