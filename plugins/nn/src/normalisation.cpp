#include "normalisation.h"

#include "training.h"

#include <vector>

namespace pipeline::nn {

namespace {
// A row's entries as a JSON list, and as the buffer `prefix_name` of the scripted module.
std::vector<double> values(const Eigen::RowVectorXd& row) { return {row.data(), row.data() + row.size()}; }
void register_row(torch::jit::Module& module, const std::string& name, const Eigen::RowVectorXd& row) {
  module.register_buffer(name, to_tensor(row).squeeze(0));
}
}  // namespace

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
  register_row(module, prefix + "_mean", mean);
  register_row(module, prefix + "_std", std);
}

nlohmann::json Normalisation::to_json() const {
  return {{"mean", values(mean)}, {"std", values(std)}};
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
  register_row(module, prefix + "_low", low);
  register_row(module, prefix + "_high", high);
}

nlohmann::json InputRange::to_json() const {
  return {{"low", values(low)}, {"high", values(high)}};
}

}  // namespace pipeline::nn
