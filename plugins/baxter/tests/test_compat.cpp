// The compatibility planner with small test doubles of the grammar's and the network's terms.
#include "compat_planner.h"
#include "trial_runner.h"
#include "world_fixture.h"

#include <pipe/error.h>

#include <gtest/gtest.h>

#include <map>

namespace pipeline::baxter {
namespace {

using Sentence = std::vector<std::string>;

// p(next | prefix) from sentence counts: a stand-in for the grammar's Earley prefix term.
struct CorpusTerm : TopDownTerm {
  std::vector<std::pair<Sentence, double>> corpus;
  Distribution next(const std::vector<std::string>& prefix) const override {
    Distribution d;
    double total = 0;
    for (const auto& [s, w] : corpus) {
      if (s.size() < prefix.size() || !std::equal(prefix.begin(), prefix.end(), s.begin())) continue;
      d.probabilities[s.size() == prefix.size() ? "end" : s[prefix.size()]] += w;
      total += w;
    }
    if (total == 0) throw Error("prefix not in the grammar");
    for (auto& [k, p] : d.probabilities) p /= total;
    return d;
  }
  std::vector<std::string> vocabulary() const override { return {"approach", "push", "pinch", "grasp_right", "twist", "pull"}; }
};

// A haptic term that reads the observation: after a twist it says pull only when the wrist
// holds a wound-up torque (the lid turned), else push again.
struct HapticTerm : BottomUpTerm {
  mutable std::vector<Eigen::VectorXd> seen;
  Distribution next(const Eigen::VectorXd& o, const std::string& current) const override {
    seen.push_back(o);
    if (current == "twist") return Distribution({{"pull", o[5] > 1.0 ? 0.9 : 0.1}, {"push", o[5] > 1.0 ? 0.1 : 0.9}});
    if (current == "push" || current == "pinch" || current == "grasp_right") return Distribution({{"twist", 0.95}, {"pull", 0.05}});
    return Distribution({{"end", 1.0}});
  }
};

struct RecordingUpdate : GrammarUpdate {
  mutable std::vector<std::vector<Sentence>> calls;
  std::shared_ptr<const TopDownTerm> with_sequences(const std::vector<Sentence>& executed) const override {
    calls.push_back(executed);
    auto t = std::make_shared<CorpusTerm>();
    t->corpus = {{{"approach", "push", "twist", "pull"}, 1.0}};
    for (const auto& s : executed) t->corpus.push_back({s, 10.0});
    return t;
  }
};

std::shared_ptr<CorpusTerm> grammar() {
  auto t = std::make_shared<CorpusTerm>();
  t->corpus = {{{"approach", "push", "twist", "pull"}, 5},
               {{"approach", "pinch", "twist", "pull"}, 1},
               {{"approach", "grasp_right", "twist", "pull"}, 4}};
  return t;
}

TEST(BaxterCompat, CombinedEnergyIsTheWeightedSumOfBothTerms) {
  auto td = grammar();
  HapticTerm bu;
  CompatOptions o;
  o.mode = PlannerMode::Combined;
  o.w_top_down = 1;
  o.w_bottom_up = 2;
  CompatibilityPlanner planner(td.get(), &bu, o);
  std::mt19937_64 rng(1);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(7);
  EXPECT_EQ(planner.next({}, obs, rng), "approach");
  EXPECT_EQ(planner.next({"approach", "push"}, obs, rng), "twist");
  EXPECT_NEAR(planner.last_energies().at("twist"), -std::log(1.0) - 2 * std::log(0.95), 1e-12);
  // After a twist the grammar only allows pull: the haptic term cannot add an ungrammatical push.
  EXPECT_EQ(planner.next({"approach", "push", "twist"}, obs, rng), "pull");
  EXPECT_EQ(planner.last_energies().count("push"), 0u);
}

TEST(BaxterCompat, BottomUpOnlyIsMarkovianAndFollowsTheObservation) {
  auto td = grammar();
  HapticTerm bu;
  CompatOptions o;
  o.mode = PlannerMode::BottomUp;
  CompatibilityPlanner planner(td.get(), &bu, o);
  std::mt19937_64 rng(1);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(7);
  EXPECT_EQ(planner.next({"approach", "push", "twist"}, obs, rng), "push") << "no wound-up torque: push again";
  obs[5] = 1.6;
  EXPECT_EQ(planner.next({"approach", "push", "twist"}, obs, rng), "pull");
}

TEST(BaxterCompat, TopDownOnlySamplesTheGrammar) {
  auto td = grammar();
  CompatOptions o;
  o.mode = PlannerMode::TopDown;
  CompatibilityPlanner planner(td.get(), nullptr, o);
  std::mt19937_64 rng(9);
  std::map<std::string, int> second;
  for (int i = 0; i < 2000; ++i) ++second[planner.next({"approach"}, Eigen::VectorXd::Zero(7), rng)];
  EXPECT_NEAR(second["pinch"] / 2000.0, 0.1, 0.03);
  EXPECT_NEAR(second["push"] / 2000.0, 0.5, 0.04);
}

TEST(BaxterCompat, MissingTermIsNamed) {
  CompatOptions o;
  o.mode = PlannerMode::Combined;
  try {
    CompatibilityPlanner planner(nullptr, nullptr, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'top_down'"), std::string::npos);
  }
}

TEST(BaxterCompat, PlannedTrialsRunInTheWorldAndOnlineLearningUpdatesTheGrammar) {
  auto td = grammar();
  HapticTerm bu;
  RecordingUpdate update;
  TrialSetup s;
  s.robot = &test_robot();
  s.world = &test_world();
  s.bottle = "compatibility/3";
  s.method = Method::Online;
  s.label = "online";
  s.top_down = td;
  s.bottom_up = &bu;
  s.grammar_update = &update;
  std::mt19937_64 rng(4);
  TrialRun run = run_trials(s, 4, rng);
  int opened = 0;
  for (const auto& t : run.records.trials) {
    opened += t.opened;
    EXPECT_EQ(t.actions.front(), "approach");
    if (t.opened) {
      EXPECT_EQ(t.actions.back(), "pull");
    }
  }
  EXPECT_GE(opened, 1);
  EXPECT_EQ(update.calls.size(), static_cast<size_t>(opened)) << "one grammar update per success";
  EXPECT_FALSE(bu.seen.empty());
  EXPECT_EQ(bu.seen.front().size(), 7) << "the haptic observation is the papers' 7-vector";
  s.grammar_update = nullptr;
  EXPECT_THROW(run_trials(s, 1, rng), Error);
}

}  // namespace
}  // namespace pipeline::baxter
