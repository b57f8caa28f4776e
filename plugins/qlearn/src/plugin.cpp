#include "stages/build_problem_stage.h"
#include "stages/hoi_units_stage.h"
#include "stages/q_learning_stage.h"
#include "stages/value_iteration_stage.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("qlearn", "0.1.0", [](pipeline::Registry& r) {
  r.stage<pipeline::qlearn::BuildProblemStage>();
  r.stage<pipeline::qlearn::QLearningStage>();
  r.stage<pipeline::qlearn::ValueIterationStage>();
  r.stage<pipeline::qlearn::HoiUnitsStage>();
})
