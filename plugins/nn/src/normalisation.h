// Per-feature standardisation, fitted on training rows and stored inside each TorchScript
// archive (buffers input_mean, input_std) so the saved network takes inputs in their own units.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

namespace pipeline::nn {

struct Normalisation {
  Eigen::RowVectorXd mean;
  Eigen::RowVectorXd std;  // a constant feature gets 1, so it passes through centred

  static Normalisation fit(const Eigen::MatrixXd& rows);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& rows) const;
  // Adds buffers <prefix>_mean and <prefix>_std to the module.
  void register_buffers(torch::jit::Module& module, const std::string& prefix) const;
  nlohmann::json to_json() const;
};

// The range of standardised training rows, per feature. A ReLU network extrapolates linearly
// without bound beyond the states it was trained on; clamping its standardised inputs to this
// range makes a reading past the training range answer as the nearest one seen.
struct InputRange {
  Eigen::RowVectorXd low, high;

  static InputRange fit(const Eigen::MatrixXd& standardised_rows);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& standardised_rows) const;
  // Adds buffers <prefix>_low and <prefix>_high to the module.
  void register_buffers(torch::jit::Module& module, const std::string& prefix) const;
  nlohmann::json to_json() const;
};

}  // namespace pipeline::nn
