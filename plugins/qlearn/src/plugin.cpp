#include "stages/build_problem_stage.h"
#include "stages/hoi_units_stage.h"
#include "stages/q_learning_stage.h"
#include "stages/value_iteration_stage.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("qlearn", "0.1.0", [](pipe::Registry& r) {
  r.stage<pipe::qlearn::BuildProblemStage>();
  r.stage<pipe::qlearn::QLearningStage>();
  r.stage<pipe::qlearn::ValueIterationStage>();
  r.stage<pipe::qlearn::HoiUnitsStage>();
})
