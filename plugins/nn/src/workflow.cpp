#include "workflow.h"

#include "actions.h"
#include "baselines.h"
#include "report.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <functional>
#include <map>
#include <optional>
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

namespace {

EmbodimentData paired_data(const Autoencoder& autoencoder, const HumanSamples& human,
                           const std::vector<int64_t>& human_windows, const RobotSamples& robot, uint64_t seed,
                           const std::function<Split(const EmbodimentData&)>& split_pairs) {
  EmbodimentData d;
  const std::vector<int> current = select(human.current, human_windows), next = select(human.next, human_windows);
  d.pairing = pair_robot_with_human(robot, current, next, seed);
  if (d.pairing.robot.empty()) throw Error("no robot sample shares an (action, next action) with a human window");
  const Eigen::MatrixXd codes = autoencoder.encode(select_rows(human.post, human_windows));
  d.robot = select_rows(robot.post, d.pairing.robot);
  d.code = select_rows(codes, d.pairing.human);
  d.current = select(robot.current, d.pairing.robot);
  d.next = select(robot.next, d.pairing.robot);
  d.split = split_pairs(d);
  std::vector<bool> test_partner(human_windows.size(), false);
  for (int64_t p : d.split.test) test_partner[static_cast<size_t>(d.pairing.human[static_cast<size_t>(p)])] = true;
  d.cell_mean = cell_means(codes, current, next, test_partner, d);
  return d;
}

}  // namespace

EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               double test_fraction, double validation_fraction, uint64_t seed) {
  return paired_data(autoencoder, human, human_windows, robot, seed, [&](const EmbodimentData& d) {
    return split_indices(d.pairing.robot.size(), test_fraction, validation_fraction, seed + 1);
  });
}

EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               const Split& robot_split, uint64_t seed) {
  return paired_data(autoencoder, human, human_windows, robot, seed, [&](const EmbodimentData& d) {
    std::vector<int> part(robot.size(), -1);
    for (int64_t r : robot_split.train) part[static_cast<size_t>(r)] = 0;
    for (int64_t r : robot_split.validation) part[static_cast<size_t>(r)] = 1;
    for (int64_t r : robot_split.test) part[static_cast<size_t>(r)] = 2;
    Split split;
    for (size_t p = 0; p < d.pairing.robot.size(); ++p) {
      const int where = part[static_cast<size_t>(d.pairing.robot[p])];
      if (where < 0) continue;
      (where == 0 ? split.train : where == 1 ? split.validation : split.test).push_back(static_cast<int64_t>(p));
    }
    if (split.train.empty() || split.validation.empty())
      throw Error("the held-out robot executions leave no training or no validation pairs");
    return split;
  });
}

std::vector<int> execution_folds(const RobotSamples& robot, int folds, uint64_t seed) {
  std::map<std::string, int> ids;
  std::vector<int> execution;
  for (const auto& trial : robot.trial) execution.push_back(ids.emplace(trial, static_cast<int>(ids.size())).first->second);
  return demonstration_folds(execution, robot.current, folds, seed);
}

RobotSamples select_samples(const RobotSamples& robot, const std::vector<int64_t>& rows) {
  RobotSamples out;
  out.post = select_rows(robot.post, rows);
  if (robot.rest.rows() == robot.post.rows()) out.rest = select_rows(robot.rest, rows);
  out.current = select(robot.current, rows);
  out.next = select(robot.next, rows);
  for (int64_t r : rows) out.trial.push_back(robot.trial[static_cast<size_t>(r)]);
  return out;
}

nlohmann::json TransferScores::to_json() const {
  nlohmann::json by_cell = nlohmann::json::array();
  const auto& names = action_vocabulary();
  for (const Cell& c : cells)
    by_cell.push_back({{"action", names[static_cast<size_t>(c.current)]},
                       {"next_action", names[static_cast<size_t>(c.next)]},
                       {"samples", c.samples},
                       {"scored_samples", c.scored},
                       {"residual", c.scored ? c.residual_sum / static_cast<double>(c.scored) : 0.0},
                       {"constant_predictor_residual", c.scored ? c.constant_residual_sum / static_cast<double>(c.scored) : 0.0},
                       {"mapped_next_action_correct", c.mapped_correct},
                       {"current_action_prior_correct", c.prior_correct}});
  return {{"samples", samples},
          {"scored_samples", scored},
          {"residual", residual},
          {"constant_predictor_residual", constant_residual},
          {"mapped_next_action_accuracy", mapped_accuracy},
          {"current_action_prior_accuracy", prior_accuracy},
          {"mean_code_next_action_accuracy", mean_code_accuracy},
          {"cells", by_cell}};
}

TransferScores transfer_scores(const Embodiment& mapping, const Planner& planner, const Autoencoder& autoencoder,
                               const HumanSamples& human, const RobotSamples& train, const RobotSamples& test,
                               const Eigen::MatrixXd& test_states) {
  if (test.size() == 0 || train.size() == 0) throw Error("transfer scores: no training or no test robot samples");
  if (test_states.rows() != static_cast<Eigen::Index>(test.size()))
    throw Error(fmt::format("transfer scores: {} states for {} test samples", test_states.rows(), test.size()));
  using CellKey = std::pair<int, int>;
  const Eigen::MatrixXd codes = autoencoder.encode(human.post);
  std::map<CellKey, std::pair<Eigen::RowVectorXd, int>> sums;
  for (size_t i = 0; i < human.size(); ++i) {
    auto& [sum, n] = sums[{human.current[i], human.next[i]}];
    if (n++ == 0) sum = Eigen::RowVectorXd::Zero(codes.cols());
    sum += codes.row(static_cast<Eigen::Index>(i));
  }
  const auto target = [&](int current, int next) -> std::optional<Eigen::RowVectorXd> {
    const auto it = sums.find({current, next});
    if (it == sums.end()) return std::nullopt;
    return Eigen::RowVectorXd(it->second.first / it->second.second);
  };
  Eigen::RowVectorXd constant = Eigen::RowVectorXd::Zero(codes.cols());
  int targets = 0;
  for (size_t i = 0; i < train.size(); ++i)
    if (const auto t = target(train.current[i], train.next[i])) constant += *t, ++targets;
  if (targets == 0) throw Error("transfer scores: no training robot sample lies in a cell of the human windows");
  constant /= targets;

  TransferScores s;
  s.samples = test.size();
  const Eigen::MatrixXd mapped = mapping.map(test_states);
  const std::vector<int> predicted = planner.predict(mapped, test.current);
  const std::vector<int> prior = current_action_baseline(train.current, train.next, test.current);
  std::map<CellKey, TransferScores::Cell> cells;
  for (size_t i = 0; i < test.size(); ++i) {
    TransferScores::Cell& cell = cells[{test.current[i], test.next[i]}];
    cell.current = test.current[i];
    cell.next = test.next[i];
    ++cell.samples;
    cell.mapped_correct += predicted[i] == test.next[i];
    cell.prior_correct += prior[i] == test.next[i];
    if (const auto t = target(test.current[i], test.next[i])) {
      const auto row = static_cast<Eigen::Index>(i);
      const double residual = (mapped.row(row) - *t).squaredNorm() / static_cast<double>(codes.cols());
      const double constant_residual = (constant - *t).squaredNorm() / static_cast<double>(codes.cols());
      s.residual += residual;
      s.constant_residual += constant_residual;
      cell.residual_sum += residual;
      cell.constant_residual_sum += constant_residual;
      ++cell.scored;
      ++s.scored;
    }
  }
  if (s.scored > 0) {
    s.residual /= static_cast<double>(s.scored);
    s.constant_residual /= static_cast<double>(s.scored);
  }
  for (const auto& [key, cell] : cells) s.cells.push_back(cell);
  s.mapped_accuracy = accuracy(test.next, predicted);
  s.prior_accuracy = accuracy(test.next, prior);
  const Eigen::RowVectorXd mean_code = mapping.map(train.post).colwise().mean();
  s.mean_code_accuracy =
      accuracy(test.next, planner.predict(mean_code.replicate(static_cast<Eigen::Index>(test.size()), 1), test.current));
  return s;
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
