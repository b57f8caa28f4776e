// The qlearn stages run as the engine runs them, from scripted force segments and lid states.
#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/testing.h>
#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/hoi.h>

#include <gtest/gtest.h>

#include "stages/build_problem_stage.h"
#include "stages/hoi_units_stage.h"
#include "stages/q_learning_stage.h"
#include "stages/value_iteration_stage.h"
#include "test_env.h"

namespace pipeline::qlearn {
namespace {

// Three demonstrations of grip (1), twist (2), pull (3) and release (0), one frame a segment;
// per-frame states (d in metres, theta in radians): the state changes between a segment's frame
// and the next, while that segment's force acts. The third one gives up.
void scripted(std::shared_ptr<ForceTypes>& forces, std::shared_ptr<ObjectStates>& states) {
  forces = std::make_shared<ForceTypes>();
  states = std::make_shared<ObjectStates>();
  forces->centroids = Eigen::MatrixXd::Identity(4, 8);
  const std::vector<std::vector<std::tuple<int, double, double>>> demos = {
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 2.0}, {0, 0.03, 2.0}},
      {{1, 0, 0}, {2, 0, 0}, {3, 0, 2.0}, {0, 0.03, 2.0}},
      {{0, 0, 0}, {3, 0, 0}}};  // pulls the locked lid and gives up
  for (size_t d = 0; d < demos.size(); ++d) {
    forces->demo_ids.push_back("demo" + std::to_string(d));
    ObjectStateSeries s;
    s.demo_id = forces->demo_ids.back();
    const Eigen::Index n = static_cast<Eigen::Index>(demos[d].size());
    s.time = Eigen::VectorXd::LinSpaced(n, 0, static_cast<double>(n - 1));
    s.distance.resize(n);
    s.angle.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto [type, dist, angle] = demos[d][static_cast<size_t>(i)];
      forces->segments.push_back({static_cast<int>(d), static_cast<int>(i), static_cast<int>(i), type,
                                  static_cast<double>(i), static_cast<double>(i)});
      s.distance[i] = dist;
      s.angle[i] = angle;
    }
    forces->labels.push_back(Eigen::VectorXi::Zero(n));
    states->demos.push_back(s);
  }
}

TEST(QLearnStages, FromSegmentsToHoiSequences) {
  std::shared_ptr<ForceTypes> forces;
  std::shared_ptr<ObjectStates> states;
  scripted(forces, states);
  BuildProblemStage build;
  const auto built = testing::run_stage(build, {{"force_types", {forces}}, {"states", {states}}});
  const auto problem = built.get<DecisionProblem>("problem");
  EXPECT_EQ(problem->states(), 25);
  ASSERT_EQ(built.warnings.size(), 1u);  // demo2 never reaches the goal
  EXPECT_NE(built.warnings[0].find("demo2"), std::string::npos);

  pipe_test::TempDir artifacts;
  QLearningStage learn;
  const auto learned = testing::run_stage(learn, {{"problem", {problem}}}, {{"episodes", 1500}}, 3, artifacts.path());
  const auto q = learned.get<QTable>("q_table");
  EXPECT_EQ(q->greedy_return, 1.0);
  EXPECT_GT(q->converged_episode, 0);
  EXPECT_EQ(learned.get<Table>("training")->rows(), 1500u);
  EXPECT_EQ(learned.get<Table>("evaluation")->rows(), 150u);
  EXPECT_TRUE(std::filesystem::exists(artifacts / "rewards.svg"));
  EXPECT_TRUE(std::filesystem::exists(artifacts / "q_table.svg"));

  ValueIterationStage exact;
  const auto solved = testing::run_stage(exact, {{"problem", {problem}}});
  const auto optimal = solved.get<QTable>("q_table");
  EXPECT_EQ(optimal->learner, "value_iteration");
  EXPECT_EQ(optimal->greedy_return, 1.0);

  HoiUnitsStage hoi;
  for (const auto& table : {q, optimal}) {
    const pipe_test::TempDir artifacts;
    const auto r = testing::run_stage(hoi, {{"problem", {problem}}, {"q_table", {table}}}, nlohmann::json::object(), 0,
                                      artifacts.path());
    // The state diagram: each visited state a circle (the goal yellow), each distinct unit an
    // arrow labelled with its force type and count, on labelled axes.
    const std::string svg = io::read_file(artifacts / "hoi_units.svg");
    for (const char* part : {">s0</text>", ">s1</text>", ">s21</text>", ">F2 ×2</text>", ">F3 ×2</text>",
                             "fill=\"#fde725\" stroke=\"#333\"/><text x=\"", "class=\"axis-label\" data-axis=\"x\"",
                             "class=\"axis-label\" data-axis=\"y\""})
      EXPECT_NE(svg.find(part), std::string::npos) << part << "\n" << svg;
    size_t arrows = 0;
    for (size_t at = svg.find("marker-end"); at != std::string::npos; at = svg.find("marker-end", at + 1)) ++arrows;
    EXPECT_EQ(arrows, 2u) << "s0-f2-s1 and s1-f3-s21, each in both successful demonstrations";
    const auto h = r.get<HoiSequences>("hoi");
    ASSERT_EQ(h->sequences.size(), 2u);  // the two successful demonstrations
    // demo0: states 0 (0, 0), 1 (0, 2 rad: a quarter-turn bin), 21 (3 cm up: the goal); the twist
    // turns the lid, the pull takes it off.
    ASSERT_EQ(h->sequences[0].size(), 2u);
    EXPECT_EQ(h->sequences[0][0].symbol(), "s0_f2_s1");
    EXPECT_EQ(h->sequences[0][1].symbol(), "s1_f3_s21");
  }
}

TEST(QLearnStages, NoSuccessfulDemonstrationIsAnError) {
  std::shared_ptr<ForceTypes> forces;
  std::shared_ptr<ObjectStates> states;
  scripted(forces, states);
  for (auto& s : states->demos) s.distance.setZero();
  BuildProblemStage build;
  EXPECT_THROW(testing::run_stage(build, {{"force_types", {forces}}, {"states", {states}}}), Error);
}

}  // namespace
}  // namespace pipeline::qlearn
