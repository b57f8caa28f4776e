// Reference predictors the planner's accuracy is reported against.
#pragma once

#include <cstddef>
#include <vector>

namespace pipeline::nn {

// The most frequent next action of the training set, for every test sample.
std::vector<int> majority_baseline(const std::vector<int>& train_next, size_t test_size);
// For each test sample, the most frequent next action of its current action in the training set
// (the argmax of the action prior; the majority class for an action never seen in training).
std::vector<int> current_action_baseline(const std::vector<int>& train_current, const std::vector<int>& train_next,
                                         const std::vector<int>& test_current);

}  // namespace pipeline::nn
