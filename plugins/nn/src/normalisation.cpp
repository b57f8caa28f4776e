#include "normalisation.h"

#include "training.h"

#include <vector>

namespace pipeline::nn {

Normalisation Normalisation::fit(const Eigen::MatrixXd& rows) {
  Normalisation n;
  n.mean = rows.colwise().mean();
  const Eigen::MatrixXd centred = rows.rowwise() - n.mean;
  n.std = (centred.array().square().colwise().sum() / static_cast<double>(std::max<Eigen::Index>(1, rows.rows()))).sqrt();
  for (Eigen::Index c = 0; c < n.std.size(); ++c)
    if (!(n.std(c) > 1e-8)) n.std(c) = 1.0;
  return n;
}

Eigen::MatrixXd Normalisation::apply(const Eigen::MatrixXd& rows) const {
  return ((rows.rowwise() - mean).array().rowwise() / std.array()).matrix();
}

void Normalisation::register_buffers(torch::jit::Module& module, const std::string& prefix) const {
  module.register_buffer(prefix + "_mean", to_tensor(mean).squeeze(0));
  module.register_buffer(prefix + "_std", to_tensor(std).squeeze(0));
}

nlohmann::json Normalisation::to_json() const {
  return {{"mean", std::vector<double>(mean.data(), mean.data() + mean.size())},
          {"std", std::vector<double>(std.data(), std.data() + std.size())}};
}

InputRange InputRange::fit(const Eigen::MatrixXd& standardised_rows) {
  return {standardised_rows.colwise().minCoeff(), standardised_rows.colwise().maxCoeff()};
}

Eigen::MatrixXd InputRange::apply(const Eigen::MatrixXd& standardised_rows) const {
  Eigen::MatrixXd out = standardised_rows;
  for (Eigen::Index r = 0; r < out.rows(); ++r) out.row(r) = out.row(r).cwiseMax(low).cwiseMin(high);
  return out;
}

void InputRange::register_buffers(torch::jit::Module& module, const std::string& prefix) const {
  module.register_buffer(prefix + "_low", to_tensor(low).squeeze(0));
  module.register_buffer(prefix + "_high", to_tensor(high).squeeze(0));
}

nlohmann::json InputRange::to_json() const {
  return {{"low", std::vector<double>(low.data(), low.data() + low.size())},
          {"high", std::vector<double>(high.data(), high.data() + high.size())}};
}

}  // namespace pipeline::nn
