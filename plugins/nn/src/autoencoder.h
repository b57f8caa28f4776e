// Low-dimensional embedding of the glove feature (feeling-the-force paper, section IV-C a,
// Fig. 7a, eq. 8): an encoder-decoder of the 159-d pose+force vector trained to minimise the
// squared residual of its reconstruction; its bottleneck is the fluent space.
#pragma once

#include "mlp.h"
#include "normalisation.h"
#include "training.h"

#include <pipe/vocab/models.h>

#include <Eigen/Core>
#include <torch/script.h>

#include <string>
#include <vector>

namespace pipeline::nn {

inline constexpr const char* kAutoencoderArchitecture = "tactile_autoencoder/1";

struct AutoencoderOptions {
  std::vector<int64_t> hidden = {64, 32};  // encoder widths; the decoder mirrors them
  int64_t embedding = 8;
  std::string activation = "sigmoid";      // after every layer but the reconstruction
  double input_noise = 0.1;                // std of Gaussian noise on standardised inputs while training
  double dropout = 0.0;                    // drop probability after hidden layers while training
  TrainingOptions training;
  uint64_t seed = 0;
};

struct AutoencoderResult {
  TorchScriptNetwork network;
  LossCurve curve;  // mean squared residual of standardised features (eq. 8)
};

// `train` and `validation` hold one feature vector a row; pre- and post-condition rows may be
// mixed, since both pass through the same weights.
AutoencoderResult train_autoencoder(const Eigen::MatrixXd& train, const Eigen::MatrixXd& validation,
                                    const AutoencoderOptions& options, const EpochCallback& on_epoch = {});

// The trainable form of an autoencoder, for training it further (jointly with the planner).
struct AutoencoderParts {
  Mlp encoder{nullptr};
  Mlp decoder{nullptr};
  Normalisation normalisation;
  nlohmann::json description;
};
// Rebuilds the layers of an archive this plugin wrote; errors name `what`.
AutoencoderParts autoencoder_parts(const TorchScriptNetwork& network, const std::string& what);
// The archive and description of these layers (`description` without sizes; they are added).
TorchScriptNetwork export_autoencoder(const AutoencoderParts& parts);

// A trained (or pretrained) autoencoder ready for use.
class Autoencoder {
 public:
  explicit Autoencoder(const TorchScriptNetwork& network, const std::string& what = "autoencoder");
  int64_t input_size() const { return input_; }
  int64_t embedding_size() const { return embedding_; }
  // Rows of features in their own units -> rows of codes. Errors on width mismatch or NaN.
  Eigen::MatrixXd encode(const Eigen::MatrixXd& features) const;
  Eigen::MatrixXd reconstruct(const Eigen::MatrixXd& features) const;
  // Mean squared residual over rows and features, in standardised units (eq. 8) and in raw units.
  double standardised_error(const Eigen::MatrixXd& features) const;
  double raw_error(const Eigen::MatrixXd& features) const;

 private:
  void check(const Eigen::MatrixXd& features) const;
  mutable torch::jit::Module module_;
  int64_t input_ = 0;
  int64_t embedding_ = 0;
  std::string what_;
};

// Throws pipeline::Error naming `what` when the matrix is not `cols` wide or holds a NaN or infinity.
void check_input(const Eigen::MatrixXd& m, int64_t cols, const std::string& what, const char* name);

}  // namespace pipeline::nn
