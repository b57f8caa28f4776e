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

}  // namespace pipeline::nn
