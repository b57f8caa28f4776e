// The training samples of the three networks as plain matrices and labels, independent of the
// file formats they come from.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline::nn {

// One row per human action instance (data README, human/): the glove's 159-d pose+force
// feature at the start (pre) and just before the end (post) of the action, the action itself
// and the one that followed, as indices of action_vocabulary().
struct HumanSamples {
  Eigen::MatrixXd pre;
  Eigen::MatrixXd post;
  std::vector<int> current;
  std::vector<int> next;
  // The demonstration each window belongs to (demonstration_ids); empty when not known.
  std::vector<int> demonstration;
  size_t size() const { return current.size(); }
  // Throws pipeline::Error when shapes disagree, labels are out of range or a feature is not finite.
  void validate(const std::string& what) const;
};

// The demonstration of each window. The windows of one recording follow each other without a gap
// (an instance's post-condition time is the next one's pre-condition time) and its last window's
// next action is `end`, so ordered by pre-condition time the windows form runs that each close
// with `end`: on the shared data 65 runs of 578 windows, the 65 sentences of grammar/. Throws
// pipeline::Error naming the window when a run's next action is not the action that follows.
std::vector<int> demonstration_ids(const std::vector<double>& pre_time, const std::vector<int>& current,
                                   const std::vector<int>& next, const std::string& what);

// The demonstration of each window from the names that windows built from streams carry
// (HumanWindows::demonstration; their clocks may overlap): ids in name order, so that the folds
// do not depend on the order the windows are listed in.
std::vector<int> demonstration_ids(const std::vector<std::string>& names);

// One row per robot action instance: the 7-d robot state (Fx, Fy, Fz, Tx, Ty, Tz in N and N m,
// gripper in the recordings' 0..255 units) when the next action began, i.e. the action's
// post-condition, its action and the next one.
struct RobotSamples {
  Eigen::MatrixXd post;
  // The wrench (Fx..Tz) in the first row of the sample's execution, the robot at rest before it
  // moves: the sensor's offset at that time. Empty when not known.
  Eigen::MatrixXd rest;
  std::vector<int> current;
  std::vector<int> next;
  std::vector<std::string> trial;  // the file each sample came from
  size_t size() const { return current.size(); }
  void validate(const std::string& what) const;
};

// A seeded split of n items: `test_fraction` of them held out, then `validation_fraction` of
// the rest for early stopping; each part sorted. The permutation is this file's own Fisher-Yates
// over std::mt19937_64, so a seed gives the same split on every platform.
struct Split {
  std::vector<int64_t> train, validation, test;
};
// The samples' states as another day's sensor would have read them: each sample's wrench is moved
// by `reference_rest` minus the mean resting wrench of the samples' executions (the per-day
// calibration of the mapping's transfer; the gripper is left alone). Throws when `rest` is unknown.
Eigen::MatrixXd calibrated_states(const RobotSamples& samples, const Eigen::VectorXd& reference_rest);
// The mean resting wrench over the samples' executions, each execution counted once.
Eigen::VectorXd mean_rest(const RobotSamples& samples);

Split split_indices(size_t n, double test_fraction, double validation_fraction, uint64_t seed);

// `folds` folds of whole demonstrations (no demonstration on two sides), stratified by the set of
// actions a demonstration uses (which bottle mechanism it shows): the demonstrations are shuffled
// with `seed`, ordered by stratum and dealt to the folds in turn, so each fold holds about 1/folds
// of every stratum. Returns the fold of each window.
std::vector<int> demonstration_folds(const std::vector<int>& demonstration, const std::vector<int>& current, int folds,
                                     uint64_t seed);
// Test = fold `test_fold`, validation (early stopping) = the fold after it, training = the rest.
Split fold_split(const std::vector<int>& fold_of_window, int folds, int test_fold);

// Rows of a matrix / entries of a label list, in the order given.
Eigen::MatrixXd select_rows(const Eigen::MatrixXd& m, const std::vector<int64_t>& rows);
std::vector<int> select(const std::vector<int>& labels, const std::vector<int64_t>& rows);

}  // namespace pipeline::nn
