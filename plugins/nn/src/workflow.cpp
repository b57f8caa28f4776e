#include "workflow.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <map>
#include <utility>

namespace pipeline::nn {

Eigen::MatrixXd autoencoder_rows(const HumanSamples& human, const std::vector<int64_t>& windows, bool include_pre) {
  const Eigen::MatrixXd post = select_rows(human.post, windows);
  if (!include_pre) return post;
  Eigen::MatrixXd rows(2 * post.rows(), post.cols());
  rows << select_rows(human.pre, windows), post;
  return rows;
}

PlannerSamples planner_samples(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& windows) {
  return {autoencoder.encode(select_rows(human.post, windows)), select(human.current, windows),
          select(human.next, windows)};
}

EmbodimentTargets parse_embodiment_targets(const std::string& name) {
  if (name == "cell_mean") return EmbodimentTargets::CellMean;
  if (name == "paired") return EmbodimentTargets::Paired;
  throw Error(fmt::format("unknown embodiment targets '{}' (expected cell_mean or paired)", name));
}

namespace {

// Per pair, the mean code of the candidate windows of its cell, leaving out `held_out` windows.
Eigen::MatrixXd cell_means(const Eigen::MatrixXd& codes, const std::vector<int>& current, const std::vector<int>& next,
                           const std::vector<bool>& held_out, const EmbodimentData& d) {
  using Cell = std::pair<int, int>;
  std::map<Cell, std::pair<Eigen::RowVectorXd, int>> sums, held_out_sums;
  for (size_t i = 0; i < current.size(); ++i) {
    auto& [sum, n] = (held_out[i] ? held_out_sums : sums)[{current[i], next[i]}];
    if (n++ == 0) sum = Eigen::RowVectorXd::Zero(codes.cols());
    sum += codes.row(static_cast<Eigen::Index>(i));
  }
  Eigen::MatrixXd means(d.code.rows(), d.code.cols());
  for (Eigen::Index p = 0; p < means.rows(); ++p) {
    const Cell cell{d.current[static_cast<size_t>(p)], d.next[static_cast<size_t>(p)]};
    const auto it = sums.find(cell);
    const auto& [sum, n] = it != sums.end() ? it->second : held_out_sums.at(cell);
    means.row(p) = sum / n;
  }
  return means;
}

}  // namespace

EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               double test_fraction, double validation_fraction, uint64_t seed) {
  EmbodimentData d;
  const std::vector<int> current = select(human.current, human_windows), next = select(human.next, human_windows);
  d.pairing = pair_robot_with_human(robot, current, next, seed);
  if (d.pairing.robot.empty()) throw Error("no robot sample shares an (action, next action) with a human window");
  const Eigen::MatrixXd codes = autoencoder.encode(select_rows(human.post, human_windows));
  d.robot = select_rows(robot.post, d.pairing.robot);
  d.code = select_rows(codes, d.pairing.human);
  d.current = select(robot.current, d.pairing.robot);
  d.next = select(robot.next, d.pairing.robot);
  d.split = split_indices(d.pairing.robot.size(), test_fraction, validation_fraction, seed + 1);
  std::vector<bool> test_partner(human_windows.size(), false);
  for (int64_t p : d.split.test) test_partner[static_cast<size_t>(d.pairing.human[static_cast<size_t>(p)])] = true;
  d.cell_mean = cell_means(codes, current, next, test_partner, d);
  return d;
}

EmbodimentScores embodiment_scores(const Eigen::MatrixXd& mapped, const EmbodimentData& data,
                                   const std::vector<int64_t>& rows) {
  if (mapped.rows() != static_cast<Eigen::Index>(rows.size()) || mapped.cols() != data.code.cols())
    throw Error(fmt::format("embodiment scores: {} x {} mapped states for {} pairs of {}-d codes", mapped.rows(),
                            mapped.cols(), rows.size(), data.code.cols()));
  const auto mse = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).array().square().mean(); };
  const auto constant = [&](const Eigen::MatrixXd& targets) {
    const Eigen::RowVectorXd mean = select_rows(targets, data.split.train).colwise().mean();
    return mse(select_rows(targets, rows), mean.replicate(static_cast<Eigen::Index>(rows.size()), 1));
  };
  EmbodimentScores s;
  s.residual = mse(mapped, select_rows(data.code, rows));
  s.constant_residual = constant(data.code);
  s.cell_mean_residual = mse(mapped, select_rows(data.cell_mean, rows));
  s.cell_mean_constant_residual = constant(data.cell_mean);
  return s;
}

}  // namespace pipeline::nn
