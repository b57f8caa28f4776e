#include "stages/stages.h"

#include <pipe/plugin.h>

PIPE_PLUGIN("nn", "0.1.0", [](pipe::Registry& r) {
  r.stage<pipe::nn::ReadRobotTrials>();
  r.stage<pipe::nn::TrainAutoencoder>();
  r.stage<pipe::nn::TrainPlanner>();
  r.stage<pipe::nn::TrainEmbodiment>();
  r.stage<pipe::nn::LoadNetworks>();
  r.stage<pipe::nn::MakeBottomUp>();
})
