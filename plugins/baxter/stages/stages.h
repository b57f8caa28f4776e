// Registration of the plugin's stages, one source file each.
#pragma once

#include <pipe/context.h>
#include <pipe/registry.h>
#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/bottle_world.h>
#include <pipe/vocab/robot.h>
#include <pipe/vocab/trials.h>

namespace pipeline::baxter {

void register_primitives_stage(Registry& r);
void register_world_stage(Registry& r);
void register_mirror_plan_stage(Registry& r);
void register_trajectory_stage(Registry& r);
void register_trajectory_baseline_stage(Registry& r);
void register_execute_stage(Registry& r);
void register_evaluate_stage(Registry& r);
void register_trial_viewer_stage(Registry& r);
void register_recorded_wrench_stage(Registry& r);

}  // namespace pipeline::baxter
