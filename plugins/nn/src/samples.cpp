#include "samples.h"

#include "actions.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <cmath>
#include <random>

namespace pipeline::nn {

namespace {

void check_labels(const std::vector<int>& labels, const std::string& what, const char* field) {
  const int n = static_cast<int>(action_vocabulary().size());
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] < 0 || labels[i] >= n)
      throw Error(fmt::format("{}: sample {} has {} action index {} outside 0..{}", what, i, field, labels[i], n - 1));
}

void check_finite(const Eigen::MatrixXd& m, const std::string& what, const char* field) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(r, c)))
        throw Error(fmt::format("{}: {} feature {} of sample {} is not finite ({})", what, field, c, r, m(r, c)));
}

}  // namespace

void HumanSamples::validate(const std::string& what) const {
  const auto n = static_cast<Eigen::Index>(current.size());
  if (next.size() != current.size() || pre.rows() != n || post.rows() != n)
    throw Error(fmt::format("{}: {} pre rows, {} post rows, {} current and {} next labels disagree", what, pre.rows(),
                            post.rows(), current.size(), next.size()));
  if (pre.cols() != post.cols())
    throw Error(fmt::format("{}: pre features have {} columns, post features {}", what, pre.cols(), post.cols()));
  if (n == 0) throw Error(fmt::format("{}: no samples", what));
  check_labels(current, what, "current");
  check_labels(next, what, "next");
  check_finite(pre, what, "pre-condition");
  check_finite(post, what, "post-condition");
}

void RobotSamples::validate(const std::string& what) const {
  const auto n = static_cast<Eigen::Index>(current.size());
  if (next.size() != current.size() || post.rows() != n)
    throw Error(fmt::format("{}: {} state rows, {} current and {} next labels disagree", what, post.rows(),
                            current.size(), next.size()));
  if (post.cols() != 7) throw Error(fmt::format("{}: robot states have {} columns, expected 7", what, post.cols()));
  if (n == 0) throw Error(fmt::format("{}: no samples", what));
  check_labels(current, what, "current");
  check_labels(next, what, "next");
  check_finite(post, what, "robot");
  if (rest.size() > 0 && (rest.rows() != n || rest.cols() != 6))
    throw Error(fmt::format("{}: {} x {} resting wrenches for {} samples, expected 6 columns", what, rest.rows(), rest.cols(), n));
}

Eigen::VectorXd mean_rest(const RobotSamples& samples) {
  if (samples.rest.rows() != static_cast<Eigen::Index>(samples.size()) || samples.rest.cols() != 6)
    throw Error("robot samples carry no resting wrench of their executions (columns rest_Fx..rest_Tz)");
  std::map<std::string, Eigen::Index> first_sample;
  for (size_t i = 0; i < samples.size(); ++i) first_sample.emplace(samples.trial[i], static_cast<Eigen::Index>(i));
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(6);
  for (const auto& [trial, row] : first_sample) mean += samples.rest.row(row).transpose();
  return mean / static_cast<double>(first_sample.size());
}

Eigen::MatrixXd calibrated_states(const RobotSamples& samples, const Eigen::VectorXd& reference_rest) {
  Eigen::MatrixXd states = samples.post;
  const Eigen::RowVectorXd shift = (reference_rest - mean_rest(samples)).transpose();
  states.leftCols(6).rowwise() += shift;
  return states;
}

Split split_indices(size_t n, double test_fraction, double validation_fraction, uint64_t seed) {
  if (!(test_fraction >= 0 && test_fraction < 1) || !(validation_fraction > 0 && validation_fraction < 1))
    throw Error(fmt::format("split fractions must lie in [0, 1) (test {}) and (0, 1) (validation {})", test_fraction,
                            validation_fraction));
  std::vector<int64_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<int64_t>(i);
  std::mt19937_64 rng(seed);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng() % i]);

  const auto n_test = static_cast<size_t>(std::floor(test_fraction * static_cast<double>(n)));
  const size_t rest = n - n_test;
  const auto n_validation = std::max<size_t>(1, static_cast<size_t>(std::floor(validation_fraction * static_cast<double>(rest))));
  if (rest < n_validation + 1)
    throw Error(fmt::format("{} samples are too few for a test fraction of {} and a validation fraction of {}", n,
                            test_fraction, validation_fraction));
  Split split;
  split.test.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_test));
  split.validation.assign(order.begin() + static_cast<std::ptrdiff_t>(n_test),
                          order.begin() + static_cast<std::ptrdiff_t>(n_test + n_validation));
  split.train.assign(order.begin() + static_cast<std::ptrdiff_t>(n_test + n_validation), order.end());
  for (auto* part : {&split.train, &split.validation, &split.test}) std::sort(part->begin(), part->end());
  return split;
}

std::vector<int> demonstration_ids(const std::vector<double>& pre_time, const std::vector<int>& current,
                                   const std::vector<int>& next, const std::string& what) {
  if (pre_time.size() != current.size() || next.size() != current.size())
    throw Error(fmt::format("{}: {} window times for {} windows", what, pre_time.size(), current.size()));
  std::vector<size_t> order(current.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pre_time[a] < pre_time[b]; });
  std::vector<int> id(current.size(), -1);
  int demonstration = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t w = order[k];
    id[w] = demonstration;
    if (next[w] == 0) {
      ++demonstration;
    } else if (k + 1 == order.size() || current[order[k + 1]] != next[w]) {
      throw Error(fmt::format("{}: window {} (time {}) is followed by '{}' but its next action is '{}'; the windows "
                              "do not form demonstrations that end with 'end'",
                              what, w, pre_time[w], k + 1 == order.size() ? "nothing" : action_vocabulary()[static_cast<size_t>(current[order[k + 1]])],
                              action_vocabulary()[static_cast<size_t>(next[w])]));
    }
  }
  return id;
}

std::vector<int> demonstration_ids(const std::vector<std::string>& names) {
  std::map<std::string, int> ids;
  for (const std::string& name : names) ids.emplace(name, 0);
  int next_id = 0;
  for (auto& entry : ids) entry.second = next_id++;
  std::vector<int> out;
  out.reserve(names.size());
  for (const std::string& name : names) out.push_back(ids.at(name));
  return out;
}

std::vector<int> demonstration_folds(const std::vector<int>& demonstration, const std::vector<int>& current, int folds,
                                     uint64_t seed) {
  if (demonstration.size() != current.size())
    throw Error(fmt::format("{} demonstration ids for {} windows", demonstration.size(), current.size()));
  const int count = demonstration.empty() ? 0 : *std::max_element(demonstration.begin(), demonstration.end()) + 1;
  if (folds < 2 || folds > count)
    throw Error(fmt::format("{} folds need at least that many demonstrations (there are {})", folds, count));
  std::vector<std::set<int>> actions(static_cast<size_t>(count));
  for (size_t i = 0; i < current.size(); ++i) actions[static_cast<size_t>(demonstration[i])].insert(current[i]);

  std::vector<int> order(static_cast<size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  // Stable: within a stratum the shuffled order stays.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return actions[static_cast<size_t>(a)] < actions[static_cast<size_t>(b)]; });
  std::vector<int> fold_of_demonstration(static_cast<size_t>(count));
  for (size_t k = 0; k < order.size(); ++k) fold_of_demonstration[static_cast<size_t>(order[k])] = static_cast<int>(k % static_cast<size_t>(folds));
  std::vector<int> fold(demonstration.size());
  for (size_t i = 0; i < fold.size(); ++i) fold[i] = fold_of_demonstration[static_cast<size_t>(demonstration[i])];
  return fold;
}

Split fold_split(const std::vector<int>& fold_of_window, int folds, int test_fold) {
  if (test_fold < 0 || test_fold >= folds)
    throw Error(fmt::format("test fold {} outside 0..{}", test_fold, folds - 1));
  const int validation_fold = (test_fold + 1) % folds;
  Split split;
  for (size_t i = 0; i < fold_of_window.size(); ++i) {
    const int f = fold_of_window[i];
    auto& part = f == test_fold ? split.test : f == validation_fold ? split.validation : split.train;
    part.push_back(static_cast<int64_t>(i));
  }
  return split;
}

Eigen::MatrixXd select_rows(const Eigen::MatrixXd& m, const std::vector<int64_t>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

std::vector<int> select(const std::vector<int>& labels, const std::vector<int64_t>& rows) {
  std::vector<int> out;
  out.reserve(rows.size());
  for (int64_t r : rows) out.push_back(labels[static_cast<size_t>(r)]);
  return out;
}

}  // namespace pipeline::nn
