// The nn plugin's stages. Specs (ports, parameters) are declared here; each run() lives in its
// own source file.
#pragma once

#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/models.h>
#include <pipe/vocab/planning.h>
#include <pipe/vocab/windows.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline::nn {

// Parameters every training stage has; defaults differ per network.
class TrainingStage : public Stage {
 public:
  struct Defaults {
    double learning_rate;
    int64_t batch_size;
    int64_t max_epochs;
    int64_t patience;
    double weight_decay = 0.0;
  };
  TrainingStage(std::string name, std::string doc, Defaults d);

  Param<double> learning_rate;
  Param<double> weight_decay;
  Param<int64_t> batch_size;
  Param<int64_t> max_epochs;
  Param<int64_t> patience;
  Param<double> test_fraction;
  Param<double> validation_fraction;
  Param<int64_t> threads;
  Param<int64_t> split_seed;
  // Human window splits (autoencoder and planner).
  Param<std::string> split;
  Param<int64_t> folds;
  Param<int64_t> test_fold;
  Param<bool> refit;
};

struct ReadRobotTrials : Stage {
  ReadRobotTrials();
  Output<Table> samples = output<Table>(
      "samples", "One row per robot action instance: trial, action, next_action, Fx, Fy, Fz, Tx, Ty, Tz, gripper, "
                 "and rest_Fx .. rest_Tz, the wrench in the first row of its execution (the robot at rest).");
  Param<std::filesystem::path> directory =
      param("directory", std::filesystem::path(), "Folder of Baxter trial CSVs (robot/ of the OpenBottle data).").required().existing();
  Param<std::string> pattern = param("pattern", "success", "Only files whose name contains this text are read (\"\": all); the others are named in a warning.");
  void run(Context& ctx) const override;
};

struct TrainAutoencoder : TrainingStage {
  TrainAutoencoder();
  Input<HumanWindows> windows = input<HumanWindows>("windows", "Labelled pre/post-condition glove windows.");
  Output<TactileAutoencoder> autoencoder = output<TactileAutoencoder>("autoencoder", "The trained autoencoder.");
  Output<Json> metrics = output<Json>("metrics", "Test reconstruction error, sizes, epochs, training time.");
  Output<Table> loss_curve = output<Table>("loss_curve", "Training and validation loss per epoch.");
  Param<int64_t> embedding = param<int64_t>("embedding", 8, "Size of the fluent embedding (8 in the paper, 6 in the thesis).").range(1, 64);
  Param<std::vector<int64_t>> hidden = param<std::vector<int64_t>>("hidden", {64, 32}, "Encoder hidden widths; the decoder mirrors them.").range(1, 4096);
  Param<std::string> activation = param("activation", "sigmoid", "Non-linearity of every layer but the reconstruction.").choices({"sigmoid", "tanh", "relu"});
  Param<bool> include_pre = param("include_pre", true, "Train on pre- as well as post-condition rows (shared weights).");
  Param<double> input_noise = param("input_noise", 0.1, "Std of Gaussian noise on standardised inputs while training.").range(0, 10);
  Param<double> dropout = param("dropout", 0.0, "Drop probability after hidden layers while training.").range(0, 0.9);
  void run(Context& ctx) const override;
};

struct TrainPlanner : TrainingStage {
  TrainPlanner();
  Input<HumanWindows> windows = input<HumanWindows>("windows", "Labelled pre/post-condition glove windows.");
  Input<TactileAutoencoder> autoencoder = input<TactileAutoencoder>("autoencoder", "Embeds the post-conditions.");
  Output<NextActionPlanner> planner = output<NextActionPlanner>("planner", "The trained bottom-up planner.");
  Output<TactileAutoencoder> embedding = output<TactileAutoencoder>(
      "embedding", "The autoencoder whose codes the planner reads: fine-tuned when joint, else the input.");
  Output<Json> metrics = output<Json>("metrics", "Test next-action accuracy against baselines, per-action accuracy.");
  Output<Table> confusion = output<Table>("confusion", "Test confusion matrix: rows true next action, columns predicted.");
  Output<Table> loss_curve = output<Table>("loss_curve", "Training and validation loss per epoch.");
  Param<std::vector<int64_t>> hidden = param<std::vector<int64_t>>("hidden", {}, "Hidden widths (none: the paper's 21 -> 13 classifier).").range(1, 4096);
  Param<std::string> activation = param("activation", "sigmoid", "Non-linearity of hidden layers.").choices({"sigmoid", "tanh", "relu"});
  Param<bool> predict_current = param("predict_current", false, "Also predict the current action from the embedding (thesis section 5.1).");
  Param<bool> joint = param("joint", false, "Train the autoencoder and the planner simultaneously (thesis section 5.1).");
  Param<double> reconstruction_weight = param("reconstruction_weight", 1.0, "Weight of the eq. 8 residual in the joint loss.").range(0, 1000);
  Param<double> input_noise = param("input_noise", 0.1, "Std of Gaussian noise on standardised features in joint training.").range(0, 10);
  void run(Context& ctx) const override;
};

struct TrainEmbodiment : TrainingStage {
  TrainEmbodiment();
  Input<HumanWindows> windows = input<HumanWindows>("windows", "Labelled glove windows whose embeddings are the targets.");
  Input<TactileAutoencoder> autoencoder = input<TactileAutoencoder>("autoencoder", "Embeds the human post-conditions.");
  Input<NextActionPlanner> planner = input<NextActionPlanner>("planner", "Evaluates mapped robot states (metrics only).");
  Input<Table> robot = input<Table>("robot", "Robot samples as nn.read_robot writes them.");
  Input<Table> other_day = optional_input<Table>(
      "other_day", "Robot samples of another recording day (nn.read_robot), never trained on: the mapping's transfer.");
  Output<EmbodimentMapping> mapping = output<EmbodimentMapping>("mapping", "The trained embodiment mapping.");
  Output<Json> metrics = output<Json>("metrics",
                                      "Test residuals (against paired windows and cell means) beside constant "
                                      "predictors; next-action accuracy of mapped states and of the current action alone.");
  Output<Table> loss_curve = output<Table>("loss_curve", "Training and validation loss per epoch.");
  Param<std::vector<int64_t>> hidden = param<std::vector<int64_t>>("hidden", {256}, "Hidden widths (paper: 7 -> 256 -> 8).").range(1, 4096);
  Param<std::string> activation = param("activation", "relu", "Non-linearity of hidden layers.").choices({"sigmoid", "tanh", "relu"});
  Param<std::string> targets =
      param("targets", "cell_mean",
            "Regression target of a robot sample: the mean embedding of the human windows of its (action, next "
            "action) cell, or one randomly paired window of that cell as in the original code.")
          .choices({"cell_mean", "paired"});
  Param<bool> calibrate_days = param(
      "calibrate_days", true,
      "Score other_day with its wrenches moved by the difference of the two days' mean resting wrench (the first "
      "row of each execution): the wrist sensor's offset drifts between days by several newtons.");
  Param<bool> clamp_to_training_range = param(
      "clamp_to_training_range", true,
      "Clamp each standardised input of the mapping to the range of its training states, inside the archive (so "
      "nn.apply and the bottom-up term do the same): a ReLU mapping extrapolates linearly beyond them.");
  Param<bool> bias_noise = param(
      "bias_noise", true,
      "Train on wrenches with Gaussian noise of the sensor bias's spread between executions, measured on the training "
      "executions (the pooled within-cell sd of the wrench when `move` ends: still, gripper open, no contact).");
  void run(Context& ctx) const override;
};

struct FoldReport : Stage {
  FoldReport();
  InputList<Json> folds = input_list<Json>(
      "folds", "nn.train_planner or nn.train_embodiment metrics (all of one kind), one per held-out fold of the same folds.");
  Output<Json> report = output<Json>("report", "Mean, standard deviation and per-fold values of each figure.");
  Output<Table> per_fold = output<Table>("per_fold", "One row per fold: sample counts and the figures.");
  void run(Context& ctx) const override;
};

struct LoadNetworks : Stage {
  LoadNetworks();
  Output<TactileAutoencoder> autoencoder = output<TactileAutoencoder>("autoencoder", "The loaded autoencoder.");
  Output<NextActionPlanner> planner = output<NextActionPlanner>("planner", "The loaded planner.");
  Output<EmbodimentMapping> mapping = output<EmbodimentMapping>("mapping", "The loaded embodiment mapping.");
  Param<std::filesystem::path> directory = param("directory", std::filesystem::path(),
      "Folder with autoencoder/, planner/ and mapping/, each holding network.pt and network.json.").required().existing();
  void run(Context& ctx) const override;
};

// The trained mapping and planner on a robot recording table they were not trained on: each
// sample's state mapped into the human embedding and the planner's next-action distribution there.
struct ApplyNetworks : Stage {
  ApplyNetworks();
  Input<EmbodimentMapping> mapping = input<EmbodimentMapping>("mapping", "Robot state -> human embedding (nn.train_embodiment).");
  Input<NextActionPlanner> planner = input<NextActionPlanner>("planner", "p(next action | embedding, current action) (nn.train_planner).");
  Input<Table> robot = input<Table>("robot", "Robot samples to apply the networks to, as nn.read_robot writes them.");
  Input<Table> reference = optional_input<Table>(
      "reference", "The robot samples the mapping was trained on (nn.read_robot): the current-action prior is fitted "
                   "on them and, with calibrate_days, their resting wrench calibrates `robot`. Without it the prior is "
                   "fitted on `robot` itself (in-sample) and no calibration is done.");
  Output<Matrix> embeddings = output<Matrix>("embeddings", "Mapped embeddings, one row per robot sample.");
  Output<Matrix> distributions = output<Matrix>(
      "distributions", "p(next action), one row per robot sample, one column per action of the planner's vocabulary.");
  Output<Json> metrics = output<Json>(
      "metrics", "Sample and execution counts, next-action accuracy of the mapped states beside the current-action prior.");
  Param<bool> calibrate_days = param(
      "calibrate_days", true,
      "With `reference`: move the wrenches of `robot` by the difference of the two tables' mean resting wrench, as "
      "nn.train_embodiment scores its other_day.");
  void run(Context& ctx) const override;
};

struct MakeBottomUp : Stage {
  MakeBottomUp();
  Input<NextActionPlanner> planner = input<NextActionPlanner>("planner", "p(next action | embedding, current action).");
  Input<EmbodimentMapping> mapping = input<EmbodimentMapping>("mapping", "Robot state -> human embedding.");
  Output<BottomUpTerm> term = output<BottomUpTerm>("term", "p(next action | robot observation, current action).");
  void run(Context& ctx) const override;
};

}  // namespace pipeline::nn
