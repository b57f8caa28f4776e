// Bottom-up action planner p(a_{k+1} | a_k, f_k) (feeling-the-force paper, section IV-C b,
// Fig. 7b): a classifier of the next action from the fluent embedding of the previous action's
// post-condition and a one-hot of the current action, trained with softmax cross-entropy. The
// thesis variant (section 5.1) also predicts the current action from the embedding alone.
#pragma once

#include "training.h"

#include <pipe/vocab/models.h>

#include <Eigen/Core>
#include <torch/script.h>

#include <string>
#include <vector>

namespace pipeline::nn {

inline constexpr const char* kPlannerArchitecture = "next_action_planner/1";

struct PlannerOptions {
  std::vector<int64_t> hidden = {};  // none: the paper's 21 -> 13 network
  std::string activation = "sigmoid";
  bool predict_current = false;      // the thesis's extra head: embedding -> current action
  double current_weight = 1.0;       // weight of that head's cross-entropy in the loss
  TrainingOptions training;
  uint64_t seed = 0;
};

struct PlannerSamples {
  Eigen::MatrixXd codes;  // embeddings, one a row
  std::vector<int> current;
  std::vector<int> next;
};

struct PlannerResult {
  TorchScriptNetwork network;
  LossCurve curve;  // cross-entropy (plus the weighted current-action term)
};

PlannerResult train_planner(const PlannerSamples& train, const PlannerSamples& validation,
                            const PlannerOptions& options, const EpochCallback& on_epoch = {});

// The thesis's variant (section 5.1, "all elements of the network are trained simultaneously"),
// which the original code also follows: the planner and the autoencoder are trained together,
// loss = cross-entropy + reconstruction_weight x eq. 8 residual, so the embedding is shaped by
// the next action as well as by the reconstruction. Starts from a trained autoencoder.
struct JointSamples {
  Eigen::MatrixXd features;  // post-condition feature rows, in their own units
  std::vector<int> current;
  std::vector<int> next;
};
struct JointPlannerResult {
  PlannerResult planner;
  TorchScriptNetwork autoencoder;  // the fine-tuned autoencoder the planner's codes come from
};
JointPlannerResult train_planner_jointly(const TorchScriptNetwork& autoencoder, const JointSamples& train,
                                         const JointSamples& validation, const PlannerOptions& options,
                                         double reconstruction_weight, double input_noise,
                                         const EpochCallback& on_epoch = {});

class Planner {
 public:
  explicit Planner(const TorchScriptNetwork& network, const std::string& what = "planner");
  int64_t embedding_size() const { return embedding_; }
  const std::vector<std::string>& actions() const { return actions_; }
  bool predicts_current() const { return predicts_current_; }
  // Rows of p(next action) over actions(), one per (code, current action).
  Eigen::MatrixXd probabilities(const Eigen::MatrixXd& codes, const std::vector<int>& current) const;
  std::vector<int> predict(const Eigen::MatrixXd& codes, const std::vector<int>& current) const;
  // p(current action | code) of the thesis head; throws when the network has none.
  Eigen::MatrixXd current_probabilities(const Eigen::MatrixXd& codes) const;

 private:
  mutable torch::jit::Module module_;
  int64_t embedding_ = 0;
  std::vector<std::string> actions_;
  bool predicts_current_ = false;
  std::string what_;
};

// Index of the largest entry of each row (the first on a tie).
std::vector<int> argmax_rows(const Eigen::MatrixXd& m);

}  // namespace pipeline::nn
