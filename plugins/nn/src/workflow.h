// How the stages (and tests) turn human and robot samples into each network's training sets,
// so that every caller splits and pairs the data the same way.
#pragma once

#include "autoencoder.h"
#include "embodiment.h"
#include "planner.h"
#include "samples.h"

#include <vector>

namespace pipeline::nn {

// The feature rows of these windows: their post-conditions, preceded by their pre-conditions
// when `include_pre` (the pre- and post-condition autoencoders share weights).
Eigen::MatrixXd autoencoder_rows(const HumanSamples& human, const std::vector<int64_t>& windows, bool include_pre);

// Embeddings of these windows' post-conditions with their current and next actions.
PlannerSamples planner_samples(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& windows);

// Robot/human pairs for the embodiment mapping and their split (indices into the pair list).
struct EmbodimentData {
  Pairing pairing;
  Split split;
  Eigen::MatrixXd robot;  // one row per pair: the robot post-condition state
  Eigen::MatrixXd code;   // one row per pair: the paired human embedding
  std::vector<int> current, next;
};
// Pairs robot samples with human windows of the same (action, next action); `human_windows`
// restricts the candidates (e.g. to the autoencoder's training windows).
EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               double test_fraction, double validation_fraction, uint64_t seed);

}  // namespace pipeline::nn
