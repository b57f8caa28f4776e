// Round trips of the vocabulary types this plugin pair owns, through the codecs the host uses.
#include <pipe/error.h>
#include <pipe/testing.h>
#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/hoi.h>

#include <gtest/gtest.h>

#include "test_env.h"

namespace pipeline {
namespace {

using pipeline::testing::round_trip;

TEST(VocabCodecs, ForceTypesAndClusteringRoundTrip) {
  pipe_test::TempDir tmp;
  ForceTypes t;
  t.method = "kmeans/hamerly";
  t.demo_ids = {"a", "b"};
  t.centroids = Eigen::MatrixXd::Random(3, 5);
  t.no_force_type = 2;
  t.labels = {Eigen::VectorXi::LinSpaced(4, 0, 2), Eigen::VectorXi::Constant(2, 1)};
  t.segments = {{0, 0, 1, 0, 0.0, 0.1}, {0, 2, 3, 2, 0.2, 0.3}, {1, 0, 1, 1, 0.0, 0.1}};
  t.segment_means = Eigen::MatrixXd::Random(3, 5);
  t.type_frames = {1, 3, 2};
  t.inertia = 12.5;
  const auto back = round_trip(t, tmp / "types");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->method, t.method);
  EXPECT_EQ(back->demo_ids, t.demo_ids);
  EXPECT_EQ(back->centroids, t.centroids);
  EXPECT_EQ(back->labels[0], t.labels[0]);
  EXPECT_EQ(back->labels[1], t.labels[1]);
  EXPECT_EQ(back->segments.size(), 3u);
  EXPECT_EQ(back->segments[1].last_frame, 3);
  EXPECT_EQ(back->segments[1].t_end, 0.3);
  EXPECT_EQ(back->segment_means, t.segment_means);
  EXPECT_EQ(back->type_frames, t.type_frames);
  EXPECT_EQ(back->no_force_type, 2);

  ForceClustering c;
  c.method = "minibatch_kmeans";
  c.demo_ids = {"a"};
  c.labels = {Eigen::VectorXi::LinSpaced(5, 0, 2)};
  c.centroids = Eigen::MatrixXd::Random(3, 4);
  c.inertia = 3;
  c.iterations = 7;
  c.converged = true;
  const auto cb = round_trip(c, tmp / "clustering");
  EXPECT_EQ(cb->labels[0], c.labels[0]);
  EXPECT_EQ(cb->centroids, c.centroids);
  EXPECT_EQ(cb->iterations, 7);
  EXPECT_TRUE(cb->converged);

  // A label outside the centroids is refused on reading, naming the file and row.
  ForceClustering corrupted = c;
  corrupted.labels = {Eigen::VectorXi::Constant(3, 9)};
  try {
    round_trip(corrupted, tmp / "corrupted");
    FAIL() << "a label outside the centroids was read back";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels_0.npy: row 0"), std::string::npos) << e.what();
  }
}

TEST(VocabCodecs, HoiProblemAndQTableRoundTrip) {
  pipe_test::TempDir tmp;
  HoiSequences h;
  h.demo_ids = {"a", "b"};
  h.sequences = {{{0, 1, 2}, {2, 3, 4}}, {{0, 2, 4}}};
  h.force_means = Eigen::MatrixXd::Random(4, 3);
  h.state_values = Eigen::MatrixX2d::Random(5, 2);
  const auto hb = round_trip(h, tmp / "hoi");
  ASSERT_EQ(hb->sequences.size(), 2u);
  EXPECT_EQ(hb->sequences[0][1].symbol(), "s2_f3_s4");
  EXPECT_EQ(hb->force_means, h.force_means);
  EXPECT_EQ(hb->state_values, h.state_values);

  DecisionProblem p;
  p.distance_bins = 2;
  p.angle_bins = 2;
  p.state_values = Eigen::MatrixX2d::Random(4, 2);
  p.next_state = Eigen::MatrixXi::Constant(4, 3, -1);
  p.next_state(0, 1) = 3;
  p.goal_states = {3};
  p.start_states = {0};
  p.max_steps = 9;
  p.demos = {{"a", {0, 3}, {1, 0}, true}};
  p.force_means = Eigen::MatrixXd::Random(3, 2);
  const auto pb = round_trip(p, tmp / "problem");
  EXPECT_EQ(pb->next_state, p.next_state);
  EXPECT_EQ(pb->goal_states, p.goal_states);
  EXPECT_EQ(pb->demos[0].states, p.demos[0].states);
  EXPECT_TRUE(pb->demos[0].reaches_goal);
  EXPECT_EQ(pb->max_steps, 9);

  QTable q;
  q.learner = "q_learning";
  q.q = Eigen::MatrixXd::Random(4, 3);
  q.policy = {1, 0, 2, -1};
  q.converged_episode = 880;
  q.greedy_return = 1;
  const auto qb = round_trip(q, tmp / "q");
  EXPECT_EQ(qb->q, q.q);
  EXPECT_EQ(qb->policy, q.policy);
  EXPECT_EQ(qb->converged_episode, 880);
}

}  // namespace
}  // namespace pipeline
