// How the stages (and tests) turn human and robot samples into each network's training sets,
// so that every caller splits and pairs the data the same way.
#pragma once

#include "autoencoder.h"
#include "embodiment.h"
#include "planner.h"
#include "samples.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace pipeline::nn {

// The feature rows of these windows: their post-conditions, preceded by their pre-conditions
// when `include_pre` (the pre- and post-condition autoencoders share weights).
Eigen::MatrixXd autoencoder_rows(const HumanSamples& human, const std::vector<int64_t>& windows, bool include_pre);

// Embeddings of these windows' post-conditions with their current and next actions.
PlannerSamples planner_samples(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& windows);

// What the embodiment mapping regresses on (eq. 9). A robot post-condition of an (action, next
// action) cell is "equivalent" to every human post-condition of that cell, so eq. 9 averaged over
// the random one-to-one pairing is, up to a constant, the squared distance to the cell's mean
// embedding: `CellMean` trains on that mean and `Paired` on the random partner, as the original
// code does. On the shared data about 60 % of the embedding's variance lies within cells, so a partner
// is mostly noise that a 256-unit network learns by heart.
enum class EmbodimentTargets { CellMean, Paired };
EmbodimentTargets parse_embodiment_targets(const std::string& name);

// Robot/human pairs for the embodiment mapping and their split (indices into the pair list).
struct EmbodimentData {
  Pairing pairing;
  Split split;
  Eigen::MatrixXd robot;      // one row per pair: the robot post-condition state
  Eigen::MatrixXd code;       // one row per pair: the paired human embedding
  Eigen::MatrixXd cell_mean;  // one row per pair: the mean embedding of its cell (see embodiment_data)
  std::vector<int> current, next;
  const Eigen::MatrixXd& targets(EmbodimentTargets t) const { return t == EmbodimentTargets::CellMean ? cell_mean : code; }
};
// Pairs robot samples with human windows of the same (action, next action); `human_windows`
// restricts the candidates (e.g. to the autoencoder's training windows). A cell's mean embedding
// leaves out the partners of test pairs, so no test target reaches training; a cell whose every
// window is such a partner (only test pairs then) averages those partners.
EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               double test_fraction, double validation_fraction, uint64_t seed);
// The same pairs held out by whole robot executions: a pair goes where its robot sample's
// execution goes, `robot_split` (indices into the robot samples, e.g. fold_split of
// execution_folds).
EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               const Split& robot_split, uint64_t seed);

// Stratified folds of whole robot executions (the `trial` of each sample; demonstration_folds).
std::vector<int> execution_folds(const RobotSamples& robot, int folds, uint64_t seed);

// How a mapping does on robot samples it never saw (held-out executions, or another day), every
// figure beside what does as well without the robot's state:
// - residual: mean squared distance of the mapped state to the mean embedding of the human
//   windows of its (action, next action) cell, beside the best constant, the mean target of the
//   training samples; samples of cells no human window has are left out (`scored`);
// - next-action accuracy of the planner on the mapped state and the current action, beside the
//   current-action prior of the training robot samples (the most frequent next action after the
//   current action) and the planner on the current action with the mean training code.
struct TransferScores {
  size_t samples = 0, scored = 0;
  double residual = 0, constant_residual = 0;
  double mapped_accuracy = 0, prior_accuracy = 0, mean_code_accuracy = 0;
  // The same figures per (action, next action) cell of the test samples, so that a transfer that
  // fails shows where: its residual sums (over the cell's scored samples, 0 for a cell no human
  // window has) and how many of its next actions the mapped state and the prior get right.
  struct Cell {
    int current = 0, next = 0;
    size_t samples = 0, scored = 0, mapped_correct = 0, prior_correct = 0;
    double residual_sum = 0, constant_residual_sum = 0;
  };
  std::vector<Cell> cells;
  nlohmann::json to_json() const;
};
// `test_states` are the states mapped for `test` (its post-conditions, or calibrated_states of them).
TransferScores transfer_scores(const Embodiment& mapping, const Planner& planner, const Autoencoder& autoencoder,
                               const HumanSamples& human, const RobotSamples& train, const RobotSamples& test,
                               const Eigen::MatrixXd& test_states);

// The robot samples `rows` of `robot`, in that order.
RobotSamples select_samples(const RobotSamples& robot, const std::vector<int64_t>& rows);

// Held-out figures of a mapping on the pairs `rows`, each against a constant predictor fitted on
// the training pairs' targets of the same kind (their mean, the best constant in squared error).
struct EmbodimentScores {
  double residual = 0;           // mean squared distance to the paired human embeddings
  double constant_residual = 0;  // ... of the mean paired embedding of the training pairs
  double cell_mean_residual = 0;           // mean squared distance to the pairs' cell means
  double cell_mean_constant_residual = 0;  // ... of the mean cell-mean target of the training pairs
};
EmbodimentScores embodiment_scores(const Eigen::MatrixXd& mapped, const EmbodimentData& data,
                                   const std::vector<int64_t>& rows);

}  // namespace pipeline::nn
