#include "stages/force_types_stage.h"
#include "stages/kmeans_stage.h"
#include "stages/minibatch_stage.h"
#include "stages/select_k_stage.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("cluster", "0.1.0", [](pipeline::Registry& r) {
  r.stage<pipeline::cluster::KMeansStage>();
  r.stage<pipeline::cluster::MiniBatchStage>();
  r.stage<pipeline::cluster::ForceTypesStage>();
  r.stage<pipeline::cluster::SelectKStage>();
})
