#include "stages/stages.h"
#include "term_codec.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("nn", "0.1.0", [](pipeline::Registry& r) {
  r.stage<pipeline::nn::ReadRobotTrials>();
  r.stage<pipeline::nn::TrainAutoencoder>();
  r.stage<pipeline::nn::TrainPlanner>();
  r.stage<pipeline::nn::TrainEmbodiment>();
  r.stage<pipeline::nn::FoldReport>();
  r.stage<pipeline::nn::LoadNetworks>();
  r.stage<pipeline::nn::MakeBottomUp>();
  r.stage<pipeline::nn::ApplyNetworks>();
  pipeline::nn::register_term_codec(r);
})
