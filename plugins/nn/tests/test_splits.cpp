// Demonstrations recovered from window times and the stratified folds of whole demonstrations
// the autoencoder and planner are held out by.
#include "samples.h"

#include <pipe/error.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

namespace pipeline::nn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Action indices (action_vocabulary): 0 end, 1 approach, 7 twist, 8 push, 10 pull, 11 pinch.
struct Windows {
  std::vector<double> time;
  std::vector<int> current, next;
};
// `count` demonstrations of the given action sequence each, recorded one after the other and
// listed out of time order (as files per action list them).
void add_demonstrations(Windows& w, const std::vector<int>& actions, int count) {
  double t = w.time.empty() ? 0.0 : *std::max_element(w.time.begin(), w.time.end()) + 100.0;
  for (int d = 0; d < count; ++d, t += 50.0)
    for (size_t k = 0; k < actions.size(); ++k) {
      w.time.insert(w.time.begin(), t + static_cast<double>(k));
      w.current.insert(w.current.begin(), actions[k]);
      w.next.insert(w.next.begin(), k + 1 < actions.size() ? actions[k + 1] : 0);
    }
}

TEST(NnSplits, NamedDemonstrationsAreNumberedInNameOrderWhateverTheListing) {
  EXPECT_EQ(demonstration_ids(std::vector<std::string>{"b", "a", "b", "c", "a"}), (std::vector<int>{1, 0, 1, 2, 0}));
  EXPECT_TRUE(demonstration_ids(std::vector<std::string>{}).empty());
}

TEST(NnSplits, DemonstrationsAreTheRunsThatEndWithEnd) {
  Windows w;
  add_demonstrations(w, {1, 7, 10}, 2);
  add_demonstrations(w, {1, 8, 7, 10}, 1);
  const std::vector<int> id = demonstration_ids(w.time, w.current, w.next, "toy");
  ASSERT_EQ(id.size(), 10u);
  EXPECT_EQ(std::set<int>(id.begin(), id.end()).size(), 3u);
  // Windows one time step apart belong to the same demonstration, 50 s apart to different ones.
  for (size_t a = 0; a < id.size(); ++a)
    for (size_t b = 0; b < id.size(); ++b)
      if (std::abs(w.time[a] - w.time[b]) < 10) {
        EXPECT_EQ(id[a], id[b]) << a << " " << b;
      } else {
        EXPECT_NE(id[a], id[b]) << a << " " << b;
      }
}

TEST(NnSplits, ABrokenChainIsAnError) {
  Windows w;
  add_demonstrations(w, {1, 7, 10}, 1);
  w.next[1] = 8;  // the window at time 1 (twist) claims push comes next, but pull follows
  EXPECT_THAT([&] { demonstration_ids(w.time, w.current, w.next, "toy.mat"); },
              ThrowsMessage<Error>(HasSubstr("toy.mat: window 1")));
  Windows open;
  add_demonstrations(open, {1, 7}, 1);
  open.next[0] = 10;  // the last window does not end the demonstration
  EXPECT_THROW(demonstration_ids(open.time, open.current, open.next, "toy"), Error);
}

TEST(NnSplits, FoldsHoldWholeDemonstrationsAndEveryStratum) {
  Windows w;
  add_demonstrations(w, {1, 7, 10}, 25);        // plain bottles
  add_demonstrations(w, {1, 8, 7, 10}, 20);     // push-and-twist
  add_demonstrations(w, {1, 11, 7, 10}, 10);    // pinch-and-twist
  const std::vector<int> id = demonstration_ids(w.time, w.current, w.next, "toy");
  const std::vector<int> fold = demonstration_folds(id, w.current, 5, 3);
  std::map<int, std::set<int>> folds_of_demonstration;
  for (size_t i = 0; i < id.size(); ++i) folds_of_demonstration[id[i]].insert(fold[i]);
  for (const auto& [d, f] : folds_of_demonstration) EXPECT_EQ(f.size(), 1u) << "demonstration " << d;
  // Each fold holds a fifth of each kind of demonstration: 5 plain, 4 push, 2 pinch.
  std::map<int, std::map<int, std::set<int>>> demonstrations_by_fold_and_kind;
  for (size_t i = 0; i < id.size(); ++i)
    if (w.current[i] == 8 || w.current[i] == 11 || (w.current[i] == 1 && w.next[i] == 7))
      demonstrations_by_fold_and_kind[fold[i]][w.current[i] == 1 ? 0 : w.current[i]].insert(id[i]);
  ASSERT_EQ(demonstrations_by_fold_and_kind.size(), 5u);
  for (auto& [f, kinds] : demonstrations_by_fold_and_kind) {
    EXPECT_EQ(kinds[0].size(), 5u) << "fold " << f;
    EXPECT_EQ(kinds[8].size(), 4u) << "fold " << f;
    EXPECT_EQ(kinds[11].size(), 2u) << "fold " << f;
  }
  // Another seed deals other demonstrations; the same seed the same ones.
  EXPECT_EQ(demonstration_folds(id, w.current, 5, 3), fold);
  EXPECT_NE(demonstration_folds(id, w.current, 5, 4), fold);
}

TEST(NnSplits, FoldSplitTestsOneFoldAndStopsOnTheNext) {
  const std::vector<int> fold = {0, 1, 2, 0, 1, 2, 2};
  const Split s = fold_split(fold, 3, 2);
  EXPECT_EQ(s.test, (std::vector<int64_t>{2, 5, 6}));
  EXPECT_EQ(s.validation, (std::vector<int64_t>{0, 3}));
  EXPECT_EQ(s.train, (std::vector<int64_t>{1, 4}));
  EXPECT_THROW(fold_split(fold, 3, 3), Error);
  EXPECT_THROW(demonstration_folds({0, 0, 1}, {1, 7, 1}, 3, 0), Error);  // 3 folds of 2 demonstrations
}

}  // namespace
}  // namespace pipeline::nn
