#include "stages/force_types_stage.h"
#include "stages/kmeans_stage.h"
#include "stages/minibatch_stage.h"
#include "stages/select_k_stage.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("cluster", "0.1.0", [](pipe::Registry& r) {
  r.stage<pipe::cluster::KMeansStage>();
  r.stage<pipe::cluster::MiniBatchStage>();
  r.stage<pipe::cluster::ForceTypesStage>();
  r.stage<pipe::cluster::SelectKStage>();
})
