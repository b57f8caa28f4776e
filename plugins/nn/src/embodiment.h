// Embodiment mapping s_h = phi_hat(s_r) (feeling-the-force paper, section IV-C c, Fig. 7c,
// eq. 9): a network from the robot's haptic state to the human fluent embedding, trained on
// robot post-condition states paired with human embeddings of the same action and next action.
#pragma once

#include "samples.h"
#include "training.h"

#include <pipe/vocab/models.h>

#include <Eigen/Core>
#include <torch/script.h>

#include <string>
#include <vector>

namespace pipeline::nn {

inline constexpr const char* kEmbodimentArchitecture = "embodiment_mapping/1";
inline constexpr int64_t kRobotStateSize = 7;

struct EmbodimentOptions {
  std::vector<int64_t> hidden = {256};
  std::string activation = "relu";
  TrainingOptions training;
  uint64_t seed = 0;
  // Clamp the standardised inputs to the training rows' range (InputRange), in training's
  // validation and in the archive, so a state beyond every training state is not extrapolated.
  bool clamp_to_training_range = true;
  // Standard deviation of Gaussian noise added to each training state's wrench (Fx..Tz, N and
  // N m; empty: none): the spread of the sensor's bias between executions (bias_spread), so the
  // mapping does not learn one day's offsets as if they told the cells apart.
  Eigen::RowVectorXd wrench_noise;
};

struct EmbodimentResult {
  TorchScriptNetwork network;
  LossCurve curve;  // mean squared residual in the embedding (eq. 9)
};

EmbodimentResult train_embodiment(const Eigen::MatrixXd& robot_train, const Eigen::MatrixXd& code_train,
                                  const Eigen::MatrixXd& robot_validation, const Eigen::MatrixXd& code_validation,
                                  const EmbodimentOptions& options, const EpochCallback& on_epoch = {});

// The spread of the wrist sensor's bias between executions: the pooled within-cell standard
// deviation of the wrench (Fx..Tz) at the post-conditions of `move`, when the arm stands still at
// the cap with the gripper open and nothing touches it, so that whatever varies is the sensor's
// offset. Throws when fewer than two such samples share a cell.
Eigen::RowVectorXd bias_spread(const RobotSamples& robot);

class Embodiment {
 public:
  explicit Embodiment(const TorchScriptNetwork& network, const std::string& what = "embodiment mapping");
  int64_t embedding_size() const { return embedding_; }
  Eigen::MatrixXd map(const Eigen::MatrixXd& robot_states) const;

 private:
  mutable torch::jit::Module module_;
  int64_t embedding_ = 0;
  std::string what_;
};

// Robot samples paired one-to-one with human samples of the same (action, next action), as the
// original code pairs them: within each cell both index lists are shuffled and zipped; unpaired
// leftovers are dropped. Cells with no human sample are reported in `unmatched`.
struct Pairing {
  std::vector<int64_t> robot;  // indices into the robot samples
  std::vector<int64_t> human;  // indices into the human samples, same length
  std::vector<std::string> unmatched;  // "action -> next (n robot samples)"
  size_t dropped_robot = 0;
};
Pairing pair_robot_with_human(const RobotSamples& robot, const std::vector<int>& human_current,
                              const std::vector<int>& human_next, uint64_t seed);

}  // namespace pipeline::nn
