// The cluster stages run as the engine runs them (parameters checked, defaults filled in).
#include <pipe/error.h>
#include <pipe/testing.h>
#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/forces.h>

#include <gtest/gtest.h>

#include "stages/force_types_stage.h"
#include "stages/kmeans_stage.h"
#include "stages/minibatch_stage.h"
#include "stages/select_k_stage.h"
#include "test_env.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace pipeline::cluster {
namespace {

// Two demonstrations cycling through four noisy force patterns on 30 vertices (pattern 0: none).
std::shared_ptr<VertexForces> forces() {
  auto f = std::make_shared<VertexForces>();
  f->mesh_name = "lid";
  f->vertices = Eigen::MatrixX3d::Zero(30, 3);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int d = 0; d < 2; ++d) {
    VertexForceSeries s;
    s.demo_id = d == 0 ? "first" : "second";
    s.time = Eigen::VectorXd::LinSpaced(80, 0, 7.9);
    s.magnitude = Eigen::MatrixXd::Zero(80, 30);
    for (int t = 0; t < 80; ++t) {
      const int type = (t / 10 + d) % 4;
      if (type > 0) s.magnitude.row(t).segment(10 * (type - 1), 10).setConstant(2.0 * type);
      for (int v = 0; v < 30; ++v) s.magnitude(t, v) = std::max(0.0, s.magnitude(t, v) + noise(rng));
    }
    f->demos.push_back(s);
  }
  return f;
}

TEST(ClusterStages, KMeansThenForceTypes) {
  const auto in = forces();
  KMeansStage kmeans;
  const auto clustered = testing::run_stage(kmeans, {{"forces", {in}}}, {{"clusters", 4}, {"restarts", 2}}, 5);
  const auto clustering = clustered.get<ForceClustering>("clustering");
  EXPECT_EQ(clustering->method, "kmeans/hamerly");
  EXPECT_TRUE(clustering->converged);
  ASSERT_EQ(clustering->labels.size(), 2u);

  ForceTypesStage types;
  const auto categorized = testing::run_stage(types, {{"forces", {in}}, {"clustering", {clustering}}},
                                                nlohmann::json::object(), 5);
  const auto t = categorized.get<ForceTypes>("force_types");
  EXPECT_EQ(t->segments.size(), 16u);  // 8 runs of 10 frames per demonstration
  EXPECT_GE(t->no_force_type, 0);
  EXPECT_EQ(t->labels[0][0], t->no_force_type);
  EXPECT_TRUE(categorized.warnings.empty());

  // Same seed, same result; the engine's seed reaches the stage.
  const auto again = testing::run_stage(kmeans, {{"forces", {in}}}, {{"clusters", 4}, {"restarts", 2}}, 5);
  EXPECT_EQ(again.get<ForceClustering>("clustering")->centroids, clustering->centroids);
}

TEST(ClusterStages, MiniBatchIsASwappableClustering) {
  MiniBatchStage stage;
  const auto r = testing::run_stage(stage, {{"forces", {forces()}}}, {{"clusters", 4}, {"batch_size", 64}}, 1);
  const auto c = r.get<ForceClustering>("clustering");
  EXPECT_EQ(c->method, "minibatch_kmeans");
  EXPECT_EQ(c->centroids.rows(), 4);
}

TEST(ClusterStages, SelectKWritesTableAndPlots) {
  pipe_test::TempDir artifacts;
  SelectKStage stage;
  const auto r = testing::run_stage(stage, {{"forces", {forces()}}}, {{"k_min", 2}, {"k_max", 6}, {"restarts", 2}}, 3,
                                    artifacts.path());
  const auto table = r.get<Table>("scores");
  ASSERT_EQ(table->rows(), 5u);
  const auto& silhouette = table->numbers("silhouette");
  const auto& inertia = table->numbers("inertia");
  // Four patterns: the silhouette peaks at N = 4, and inertia falls as N grows.
  EXPECT_EQ(std::max_element(silhouette.begin(), silhouette.end()) - silhouette.begin(), 2);
  for (size_t i = 1; i < inertia.size(); ++i) EXPECT_LE(inertia[i], inertia[i - 1] * (1 + 1e-12));
  EXPECT_TRUE(std::filesystem::exists(artifacts / "select_k_inertia.svg"));
  EXPECT_TRUE(std::filesystem::exists(artifacts / "select_k_silhouette.svg"));
}

TEST(ClusterStages, BadInputIsAnError) {
  auto in = forces();
  in->demos[1].magnitude(3, 4) = std::nan("");
  KMeansStage kmeans;
  EXPECT_THROW(testing::run_stage(kmeans, {{"forces", {in}}}, {{"clusters", 4}}), Error);
  // More types than distinct frames.
  auto flat = forces();
  for (auto& d : flat->demos) d.magnitude = d.magnitude.unaryExpr([](double v) { return std::round(v); });
  EXPECT_THROW(testing::run_stage(kmeans, {{"forces", {flat}}}, {{"clusters", 40}}), Error);
  SelectKStage select;
  EXPECT_THROW(testing::run_stage(select, {{"forces", {forces()}}}, {{"k_min", 8}, {"k_max", 4}}), Error);
}

}  // namespace
}  // namespace pipeline::cluster
