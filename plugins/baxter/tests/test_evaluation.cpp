// Classification of scripted trial outcomes and the tables.
#include "evaluation.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace pipeline::baxter {
namespace {

TrialRecord trial(std::string bottle, std::string method, std::vector<std::string> actions, bool opened, bool nominal) {
  TrialRecord t;
  t.bottle = std::move(bottle);
  t.method = std::move(method);
  t.actions = std::move(actions);
  t.opened = opened;
  t.opens_nominally = nominal;
  return t;
}

TEST(BaxterEvaluation, ReadsTheHumanDemonstrations) {
  const Demonstrations d = read_demonstrations(pipe_test::openbottle_dir() / "grammar");
  EXPECT_GT(d.size(), 5u);
  EXPECT_TRUE(d.count({"approach", "grasp_right", "twist", "ungrasp_right", "move", "grasp_right", "twist", "pull"}));
}

TEST(BaxterEvaluation, ClassifiesScriptedOutcomes) {
  const Demonstrations d = read_demonstrations(pipe_test::openbottle_dir() / "grammar");
  const std::vector<std::string> human{"approach", "grasp_right", "twist", "ungrasp_right", "move", "grasp_right", "twist", "pull"};
  EXPECT_EQ(classify(trial("compatibility/5", "combined", human, true, true), LockType::None, d), Outcome::Success);
  auto extra = human;
  extra.insert(extra.end() - 1, {"ungrasp_right", "move", "grasp_right", "twist"});
  EXPECT_EQ(classify(trial("compatibility/5", "combined", extra, true, true), LockType::None, d), Outcome::SuccessExtra);
  EXPECT_EQ(classify(trial("compatibility/5", "combined", {"approach", "push", "twist", "pull"}, true, true), LockType::None, d),
            Outcome::SuccessWrong);
  // A human's push-and-twist sequence is a demonstration for a push bottle, not for one without a
  // lock (IROS'17 VI-B: there is no reason to execute anything but twist there): category 2.
  const std::vector<std::string> human_push{"approach", "push",  "twist",   "neutral",     "move",
                                            "push",     "twist", "neutral", "grasp_right", "pull"};
  ASSERT_TRUE(d.count(human_push));
  EXPECT_EQ(classify(trial("compatibility/3", "combined", human_push, true, true), LockType::PushAndTwist, d), Outcome::Success);
  EXPECT_EQ(classify(trial("compatibility/5", "combined", human_push, true, true), LockType::None, d), Outcome::SuccessWrong);
  // A human's no-lock sequence that somehow opened a push bottle is no demonstration for it.
  EXPECT_EQ(classify(trial("compatibility/3", "combined", human, true, true), LockType::PushAndTwist, d), Outcome::SuccessExtra);
  EXPECT_EQ(classify(trial("compatibility/1", "combined", {"approach", "grasp_right", "twist", "pull"}, false, false),
                     LockType::PushAndTwist, d),
            Outcome::FailureAction);
  EXPECT_EQ(classify(trial("compatibility/3", "combined", {"approach", "push", "twist", "pull"}, false, true),
                     LockType::PushAndTwist, d),
            Outcome::FailureExecution);
}

TEST(BaxterEvaluation, DemonstrationsAreAssignedToBottlesByTheirUnlockingActions) {
  const std::vector<std::string> push{"approach", "push", "twist", "pull"}, pinch{"approach", "pinch", "twist", "pull"},
      plain{"approach", "grasp_right", "twist", "pull"};
  EXPECT_TRUE(demonstrates(push, LockType::PushAndTwist));
  EXPECT_FALSE(demonstrates(push, LockType::None));
  EXPECT_FALSE(demonstrates(push, LockType::PinchAndTwist));
  EXPECT_TRUE(demonstrates(pinch, LockType::PinchAndTwist));
  EXPECT_FALSE(demonstrates(pinch, LockType::None));
  EXPECT_TRUE(demonstrates(plain, LockType::None));
  EXPECT_FALSE(demonstrates(plain, LockType::PushAndTwist));
}

TEST(BaxterEvaluation, WilsonInterval) {
  const Proportion p = wilson(5, 10);
  EXPECT_NEAR(p.rate, 0.5, 1e-12);
  EXPECT_NEAR(p.low, 0.2366, 1e-4);
  EXPECT_NEAR(p.high, 0.7634, 1e-4);
  EXPECT_NEAR(wilson(0, 20).high, 0.1611, 1e-4);
}

TEST(BaxterEvaluation, TablesInThePapersShapes) {
  const Demonstrations d = read_demonstrations(pipe_test::openbottle_dir() / "grammar");
  TrialRecords r;
  r.trials.push_back(trial("compatibility/3", "combined", {"approach", "push", "twist", "pull"}, true, true));
  r.trials.push_back(trial("compatibility/3", "combined", {"approach", "grasp_right", "twist", "pull"}, false, false));
  r.trials.push_back(trial("mirroring/1", "mirroring", {"a10", "a6", "a8", "a5"}, true, true));
  r.trials.push_back(trial("mirroring/1", "baseline", {"trajectory"}, false, false));
  r.trials.push_back(trial("compatibility/2", "online", {"approach", "pinch", "twist", "pull"}, true, true));
  const Tables t = make_tables(r, test_world(), d);
  EXPECT_NE(t.markdown.find("Table III"), std::string::npos);
  EXPECT_NE(t.markdown.find("Table 1"), std::string::npos);
  EXPECT_NE(t.markdown.find("Table 7.2"), std::string::npos);
  EXPECT_LT(t.markdown.find("Table 1"), t.markdown.find("Table III")) << "in the papers' order";
  EXPECT_LT(t.markdown.find("Table III"), t.markdown.find("Table 7.2")) << "in the papers' order";
  EXPECT_NE(t.markdown.find("(1/2)"), std::string::npos);
  // Table 1 as the paper lays it out: one table, the baseline's row B above mirroring's row M.
  const size_t table1 = t.markdown.find("### Mirroring paper, Table 1");
  ASSERT_NE(table1, std::string::npos);
  EXPECT_EQ(t.markdown.find("### Mirroring paper, Table 1", table1 + 1), std::string::npos) << "one Table 1";
  const size_t b = t.markdown.find("\n| B | 0.0%", table1), m = t.markdown.find("\n| M | 100.0%", table1);
  ASSERT_NE(b, std::string::npos) << t.markdown;
  ASSERT_NE(m, std::string::npos) << t.markdown;
  EXPECT_LT(b, m);
  EXPECT_LT(m, t.markdown.find("### ", table1 + 1)) << "M in the same table";
  // combined: 4 classes on one bottle; mirroring and baseline: 1 each; online: 5.
  EXPECT_EQ(t.cells.rows(), 4u + 1u + 1u + 5u);
  const auto& rate = t.cells.numbers("rate");
  const auto& paper = t.cells.numbers("paper");
  const auto& inside = t.cells.numbers("paper_inside");
  const auto& low = t.cells.numbers("ci_low");
  const auto& high = t.cells.numbers("ci_high");
  const auto& outcome = t.cells.strings("outcome");
  const auto& method = t.cells.strings("method");
  size_t in = 0;
  for (size_t i = 0; i < t.cells.rows(); ++i) {
    if (method[i] == "combined" && outcome[i] == "failure (action)") {
      EXPECT_DOUBLE_EQ(rate[i], 0.5);
      EXPECT_DOUBLE_EQ(paper[i], 0.13);  // Table III, bottle 3
    }
    if (method[i] == "mirroring") {
      EXPECT_DOUBLE_EQ(rate[i], 1.0);
      EXPECT_DOUBLE_EQ(paper[i], 0.692);  // Table 1, M, bottle 1
    }
    if (method[i] == "combined" && outcome[i] == "success (extra/wrong)") {
      EXPECT_DOUBLE_EQ(rate[i], 0.5);  // push, twist, pull is no human sequence
    }
    EXPECT_EQ(inside[i], paper[i] >= low[i] && paper[i] <= high[i] ? 1.0 : 0.0) << method[i] << " " << outcome[i];
    in += inside[i] > 0;
  }
  EXPECT_EQ(t.paper_cells, t.cells.rows());
  EXPECT_EQ(t.paper_inside, in);
  EXPECT_NE(t.markdown.find(fmt::format("inside the 95% interval in {} of {} cells", in, t.cells.rows())), std::string::npos);
  TrialRecords unknown;
  unknown.trials.push_back(trial("compatibility/7", "combined", {}, false, false));
  EXPECT_THROW(make_tables(unknown, test_world(), d), Error);
}

}  // namespace
}  // namespace pipeline::baxter
