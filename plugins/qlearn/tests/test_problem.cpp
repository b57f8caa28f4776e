#include <gtest/gtest.h>

#include "hoi_extraction.h"
#include "learners.h"
#include "problem_builder.h"

#include <pipe/error.h>

#include <limits>
#include <string>
#include <tuple>

namespace pipeline::qlearn {
namespace {

// One demonstration scripted as segments of (force type, frames, lid distance, lid angle): the
// object states are per frame, constant within a segment.
struct Scripted {
  std::string id;
  std::vector<std::tuple<int, int, double, double>> segments;
};

void add(const Scripted& demo, ForceTypes& forces, ObjectStates& states) {
  const int index = static_cast<int>(forces.demo_ids.size());
  forces.demo_ids.push_back(demo.id);
  ObjectStateSeries series;
  series.demo_id = demo.id;
  int frames = 0;
  for (const auto& s : demo.segments) frames += std::get<1>(s);
  series.time.resize(frames);
  series.distance.resize(frames);
  series.angle.resize(frames);
  Eigen::VectorXi labels(frames);
  int f = 0;
  for (const auto& [type, length, d, theta] : demo.segments) {
    ForceSegment seg;
    seg.demo = index;
    seg.first_frame = f;
    seg.last_frame = f + length - 1;
    seg.type = type;
    seg.t_begin = f * 0.1;
    seg.t_end = (f + length - 1) * 0.1;
    forces.segments.push_back(seg);
    for (int i = 0; i < length; ++i, ++f) {
      series.time[f] = f * 0.1;
      series.distance[f] = d;
      series.angle[f] = theta;
      labels[f] = type;
    }
  }
  forces.labels.push_back(labels);
  states.demos.push_back(series);
}

// Force types 0 (none), 1 (grip), 2 (twist), 3 (pull). Distances in metres, angles in radians:
// twisting turns the lid, pulling lifts it off (distance 0.05 is "off").
void scripted(ForceTypes& forces, ObjectStates& states) {
  forces.centroids = Eigen::MatrixXd::Identity(4, 6);
  add({"one", {{0, 3, 0.0, 0.0}, {1, 4, 0.0, 0.0}, {2, 5, 0.0, 3.0}, {3, 4, 0.0, 6.0}, {0, 2, 0.05, 6.0}}}, forces,
      states);
  add({"two", {{1, 4, 0.0, 0.0}, {2, 6, 0.0, 3.0}, {3, 2, 0.0, 6.0}, {0, 3, 0.05, 6.0}}}, forces, states);
}

TEST(BuildProblem, QuantizesSegmentsAndRecordsObservedTransitions) {
  ForceTypes forces;
  ObjectStates states;
  scripted(forces, states);
  const BuiltProblem built = build_problem(forces, states, {});
  const DecisionProblem& p = built.problem;
  EXPECT_EQ(p.states(), 25);
  EXPECT_EQ(p.actions(), 4);
  // d normalised by 0.05, theta by 6: state = 5 * d_bin + theta_bin.
  const std::vector<int> one{0, 0, 2, 4, 24};
  const std::vector<int> two{0, 2, 4, 24};
  ASSERT_EQ(p.demos.size(), 2u);
  EXPECT_EQ(p.demos[0].states, one);
  EXPECT_EQ(p.demos[1].states, two);
  EXPECT_EQ(p.demos[0].force_types, (std::vector<int>{0, 1, 2, 3, 0}));
  EXPECT_TRUE(p.demos[0].reaches_goal);
  EXPECT_EQ(p.goal_states.size(), 5u);  // the top distance bin
  EXPECT_TRUE(p.is_goal(24));
  EXPECT_EQ(p.start_states, std::vector<int>{0});
  EXPECT_EQ(p.next_state(0, 0), 0);  // no force, nothing changes
  EXPECT_EQ(p.next_state(0, 1), 2);  // a grip is followed by the twist segment's state
  EXPECT_EQ(p.next_state(2, 2), 4);
  EXPECT_EQ(p.next_state(4, 3), 24);
  EXPECT_EQ(p.next_state(2, 3), -1);
  EXPECT_EQ(p.next_state(24, 0), -1);  // the walk ends at the goal
  EXPECT_DOUBLE_EQ(p.state_values(24, 0), 0.9);
  EXPECT_TRUE(p.force_means.isApprox(forces.centroids));
  EXPECT_TRUE(built.warnings.empty());
}

TEST(BuildProblem, WarnsAboutDemonstrationsThatNeverReachTheGoal) {
  ForceTypes forces;
  ObjectStates states;
  scripted(forces, states);
  add({"gave-up", {{3, 3, 0.0, 0.0}, {0, 3, 0.0, 1.0}}}, forces, states);
  const BuiltProblem built = build_problem(forces, states, {});
  ASSERT_EQ(built.warnings.size(), 1u);
  EXPECT_NE(built.warnings[0].find("'gave-up' never reaches the goal"), std::string::npos);
  EXPECT_FALSE(built.problem.demos[2].reaches_goal);
}

TEST(BuildProblem, RefusesDataWithoutAGoalOrWithBadStates) {
  ForceTypes forces;
  ObjectStates states;
  add({"stuck", {{1, 3, 0.0, 0.0}, {2, 3, 0.0, 1.0}}}, forces, states);
  forces.centroids = Eigen::MatrixXd::Identity(4, 6);
  // The lid never moves away: normalised distances are all 0.
  EXPECT_THROW(build_problem(forces, states, {}), Error);

  ForceTypes more;
  ObjectStates bad;
  scripted(more, bad);
  bad.demos[1].angle[3] = std::numeric_limits<double>::quiet_NaN();
  try {
    build_problem(more, bad, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'two': sample 3"), std::string::npos) << e.what();
  }
  ForceTypes lonely;
  ObjectStates none;
  scripted(lonely, none);
  none.demos.pop_back();
  EXPECT_THROW(build_problem(lonely, none, {}), Error);
}

TEST(BuildProblem, AcceptsStatesAlreadyPerSegment) {
  ForceTypes forces;
  ObjectStates per_frame;
  scripted(forces, per_frame);
  ObjectStates per_segment;
  per_segment.per_segment = true;
  per_segment.normalised = true;
  per_segment.demos.push_back({"one", Eigen::VectorXd::LinSpaced(5, 0, 4), Eigen::VectorXd(5), Eigen::VectorXd(5), {}, {}, {}});
  per_segment.demos[0].distance << 0, 0, 0, 0, 1;
  per_segment.demos[0].angle << 0, 0, 0.5, 1, 1;
  per_segment.demos.push_back({"two", Eigen::VectorXd::LinSpaced(4, 0, 3), Eigen::VectorXd(4), Eigen::VectorXd(4), {}, {}, {}});
  per_segment.demos[1].distance << 0, 0, 0, 1;
  per_segment.demos[1].angle << 0, 0.5, 1, 1;
  const BuiltProblem a = build_problem(forces, per_frame, {});
  const BuiltProblem b = build_problem(forces, per_segment, {});
  EXPECT_EQ(a.problem.next_state, b.problem.next_state);
}

TEST(HoiUnits, ScriptedDemonstrationGivesItsStateChangesInOrder) {
  ForceTypes forces;
  ObjectStates states;
  scripted(forces, states);
  const DecisionProblem problem = build_problem(forces, states, {}).problem;
  bool converged = false;
  const LearnerResult solved = value_iteration(problem, {}, converged);
  ASSERT_TRUE(converged);
  const HoiResult result = extract_hoi_units(problem, solved.table, {});
  ASSERT_EQ(result.sequences.sequences.size(), 2u);
  // Demo one: 0 -grip-> 2 -twist-> 4 -pull-> 24; the no-force self-loop at the start is dropped.
  const std::vector<HoiUnit>& units = result.sequences.sequences[0];
  ASSERT_EQ(units.size(), 3u);
  EXPECT_EQ(units[0].symbol(), "s0_f1_s2");
  EXPECT_EQ(units[1].symbol(), "s2_f2_s4");
  EXPECT_EQ(units[2].symbol(), "s4_f3_s24");
  EXPECT_EQ(result.sequences.sequences[1].size(), 3u);
  EXPECT_TRUE(result.sequences.force_means.isApprox(forces.centroids));

  HoiOptions keep;
  keep.keep_unchanged = true;
  EXPECT_EQ(extract_hoi_units(problem, solved.table, keep).sequences.sequences[0].front().symbol(), "s0_f0_s0");
  HoiOptions greedy;
  greedy.mode = HoiMode::GreedyRollout;
  const auto rollout = extract_hoi_units(problem, solved.table, greedy).sequences.sequences[0];
  ASSERT_EQ(rollout.size(), 3u);
  EXPECT_EQ(rollout.back().post_state, 24);
}

}  // namespace
}  // namespace pipeline::qlearn
