#include "baselines.h"

#include "actions.h"

#include <algorithm>

namespace pipeline::nn {

namespace {
int most_frequent(const std::vector<int>& counts) {
  return static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
}
}  // namespace

std::vector<int> majority_baseline(const std::vector<int>& train_next, size_t test_size) {
  std::vector<int> counts(action_vocabulary().size(), 0);
  for (int a : train_next) ++counts[static_cast<size_t>(a)];
  return std::vector<int>(test_size, most_frequent(counts));
}

std::vector<int> current_action_baseline(const std::vector<int>& train_current, const std::vector<int>& train_next,
                                         const std::vector<int>& test_current) {
  const size_t k = action_vocabulary().size();
  std::vector<std::vector<int>> counts(k, std::vector<int>(k, 0));
  for (size_t i = 0; i < train_current.size(); ++i)
    ++counts[static_cast<size_t>(train_current[i])][static_cast<size_t>(train_next[i])];
  const int majority = majority_baseline(train_next, 1).front();
  std::vector<int> out;
  for (int a : test_current) {
    const auto& row = counts[static_cast<size_t>(a)];
    out.push_back(std::all_of(row.begin(), row.end(), [](int c) { return c == 0; }) ? majority : most_frequent(row));
  }
  return out;
}

}  // namespace pipeline::nn
