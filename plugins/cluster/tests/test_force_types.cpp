#include <gtest/gtest.h>

#include "force_categorization.h"
#include "force_frames.h"
#include "kmeans.h"
#include "minibatch_kmeans.h"
#include "silhouette.h"

#include <pipe/error.h>

#include <limits>
#include <random>

namespace pipeline::cluster {
namespace {

// Three force patterns on 12 vertices: none, a grip on vertices 0-3, a twist on vertices 6-11.
Eigen::RowVectorXd pattern(int type) {
  Eigen::RowVectorXd p = Eigen::RowVectorXd::Zero(12);
  if (type == 1) p.head(4).setConstant(3.0);
  if (type == 2) p.tail(6).setConstant(2.0);
  return p;
}

// A demonstration scripted as (type, frames) runs, with a little noise on the loaded vertices.
VertexForceSeries scripted(const std::string& id, const std::vector<std::pair<int, int>>& runs, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  int frames = 0;
  for (auto [type, length] : runs) frames += length;
  VertexForceSeries demo;
  demo.demo_id = id;
  demo.time = Eigen::VectorXd::LinSpaced(frames, 0.0, (frames - 1) * 0.01);
  demo.magnitude.resize(frames, 12);
  int f = 0;
  for (auto [type, length] : runs)
    for (int i = 0; i < length; ++i, ++f) {
      demo.magnitude.row(f) = pattern(type);
      for (int v = 0; v < 12; ++v)
        if (demo.magnitude(f, v) > 0) demo.magnitude(f, v) += noise(rng);
    }
  return demo;
}

VertexForces two_demos() {
  VertexForces forces;
  forces.mesh_name = "lid";
  forces.vertices = Eigen::MatrixX3d::Zero(12, 3);
  forces.demos.push_back(scripted("a", {{0, 5}, {1, 10}, {2, 8}, {0, 4}}, 1));
  forces.demos.push_back(scripted("b", {{1, 6}, {2, 6}, {1, 3}}, 2));
  return forces;
}

ForceClustering cluster(const VertexForces& forces, int k) {
  KMeansOptions options;
  options.clusters = k;
  const KMeansResult result = kmeans(stack_frames(forces), options);
  ForceClustering c;
  c.method = "kmeans/" + to_string(result.method);
  c.labels = split_labels(forces, result.labels);
  c.centroids = result.centroids;
  c.inertia = result.inertia;
  for (const auto& d : forces.demos) c.demo_ids.push_back(d.demo_id);
  return c;
}

TEST(ForceTypes, SegmentsFollowTheScriptedRuns) {
  const VertexForces forces = two_demos();
  const Categorization result = categorize_forces(forces, cluster(forces, 3), {});
  const ForceTypes& t = result.types;
  ASSERT_EQ(t.segments.size(), 7u);
  const int expected_first[] = {0, 5, 15, 23, 0, 6, 12};
  const int expected_last[] = {4, 14, 22, 26, 5, 11, 14};
  for (size_t s = 0; s < 7; ++s) {
    EXPECT_EQ(t.segments[s].first_frame, expected_first[s]) << s;
    EXPECT_EQ(t.segments[s].last_frame, expected_last[s]) << s;
    EXPECT_EQ(t.segments[s].demo, s < 4 ? 0 : 1);
  }
  // Same pattern, same type, across demonstrations.
  EXPECT_EQ(t.segments[1].type, t.segments[4].type);
  EXPECT_EQ(t.segments[2].type, t.segments[5].type);
  EXPECT_EQ(t.segments[0].type, t.segments[3].type);
  EXPECT_EQ(t.no_force_type, t.segments[0].type);
  EXPECT_DOUBLE_EQ(t.segments[1].t_begin, 0.05);
  EXPECT_NEAR(t.segments[1].t_end, 0.14, 1e-12);
  EXPECT_TRUE(result.warnings.empty());
}

TEST(ForceTypes, MeansAreAveragesOfTheirFrames) {
  const VertexForces forces = two_demos();
  const ForceTypes t = categorize_forces(forces, cluster(forces, 3), {}).types;
  // Segment 1 of demo a: frames 5..14.
  const Eigen::RowVectorXd segment = forces.demos[0].magnitude.middleRows(5, 10).colwise().mean();
  EXPECT_TRUE(t.segment_means.row(1).isApprox(segment, 1e-12));
  // F_k of the grip type: all 19 grip frames of both demonstrations (eq. 3).
  const int grip = t.segments[1].type;
  Eigen::RowVectorXd sum = forces.demos[0].magnitude.middleRows(5, 10).colwise().sum() +
                           forces.demos[1].magnitude.topRows(6).colwise().sum() +
                           forces.demos[1].magnitude.bottomRows(3).colwise().sum();
  EXPECT_TRUE(t.centroids.row(grip).isApprox(sum / 19.0, 1e-12));
  EXPECT_EQ(t.type_frames[static_cast<size_t>(grip)], 19);
  EXPECT_TRUE(t.centroids.row(t.no_force_type).isZero());
}

TEST(ForceTypes, ShortRunsJoinTheirPredecessor) {
  VertexForces forces;
  forces.demos.push_back(scripted("flicker", {{1, 2}, {0, 10}, {1, 1}, {0, 5}, {2, 10}}, 3));
  ForceClustering c = cluster(forces, 3);
  CategorizationOptions options;
  options.min_segment_frames = 3;
  const ForceTypes t = categorize_forces(forces, c, options).types;
  // The 2-frame start joins the no-force run after it; the 1-frame grip joins the no-force run.
  ASSERT_EQ(t.segments.size(), 2u);
  EXPECT_EQ(t.segments[0].first_frame, 0);
  EXPECT_EQ(t.segments[0].last_frame, 17);
  EXPECT_EQ(t.segments[0].type, t.no_force_type);
  EXPECT_EQ(t.segments[1].first_frame, 18);
  // Frame labels stay the clustering's (eq. 2): the absorbed grip frames keep their type.
  EXPECT_EQ(t.labels[0], c.labels[0]);
}

TEST(ForceTypes, WarnsWhenNoTypeIsForceFree) {
  VertexForces forces;
  forces.demos.push_back(scripted("always-touching", {{1, 10}, {2, 10}}, 4));
  const Categorization result = categorize_forces(forces, cluster(forces, 2), {});
  EXPECT_EQ(result.types.no_force_type, -1);
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_NE(result.warnings[0].find("no force type"), std::string::npos);
}

TEST(ForceTypes, BadInputIsRefusedWithItsLocation) {
  VertexForces forces = two_demos();
  forces.demos[1].magnitude(4, 7) = std::numeric_limits<double>::quiet_NaN();
  try {
    stack_frames(forces);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'b' frame 4 vertex 7"), std::string::npos) << e.what();
  }
  VertexForces zero = two_demos();
  for (auto& d : zero.demos) d.magnitude.setZero();
  try {
    stack_frames(zero);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("zero everywhere"), std::string::npos) << e.what();
  }
  // N larger than the number of distinct frames (3 patterns, no noise).
  VertexForces plain;
  plain.demos.push_back(scripted("plain", {{0, 5}, {1, 5}, {2, 5}}, 5));
  plain.demos[0].magnitude = plain.demos[0].magnitude.unaryExpr([](double v) { return std::round(v); });
  KMeansOptions options;
  options.clusters = 4;
  EXPECT_THROW(kmeans(stack_frames(plain), options), Error);
  // A clustering of other forces.
  ForceClustering wrong = cluster(two_demos(), 3);
  wrong.labels[0].conservativeResize(3);
  EXPECT_THROW(categorize_forces(two_demos(), wrong, {}), Error);
}

TEST(MiniBatch, ComesCloseToExactKMeansOnSeparatedClusters) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, 0.2);
  RowMatrix points(3000, 5);
  for (int i = 0; i < 3000; ++i)
    for (int j = 0; j < 5; ++j) points(i, j) = 4.0 * ((i % 6) == j) + noise(rng);
  KMeansOptions exact;
  exact.clusters = 6;
  const double best = kmeans(points, exact).inertia;
  MiniBatchOptions options;
  options.clusters = 6;
  options.batch_size = 200;
  options.seed = 3;
  const MiniBatchResult result = minibatch_kmeans(points, options);
  EXPECT_LT(result.inertia, 1.05 * best);
  EXPECT_EQ(result.labels.size(), 3000);
  const MiniBatchResult again = minibatch_kmeans(points, options);
  EXPECT_EQ(again.centroids, result.centroids);
}

TEST(Silhouette, MatchesAHandComputedExample) {
  RowMatrix points(4, 1);
  points << 0, 1, 10, 12;
  Eigen::VectorXi labels(4);
  labels << 0, 0, 1, 1;
  const SilhouetteSample sample(points, {0, 1, 2, 3});
  // a = 1, 1, 2, 2; b = 11, 10, 9.5, 11.5.
  const double expected = ((11 - 1) / 11.0 + (10 - 1) / 10.0 + (9.5 - 2) / 9.5 + (11.5 - 2) / 11.5) / 4;
  EXPECT_NEAR(sample.score(labels, 2), expected, 1e-9);
}

}  // namespace
}  // namespace pipeline::cluster
