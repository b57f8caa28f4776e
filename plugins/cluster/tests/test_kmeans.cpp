#include <gtest/gtest.h>

#include "kmeans.h"
#include "kmeans_detail.h"

#include <pipe/error.h>

#include <algorithm>
#include <cmath>

#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace pipeline::cluster {
namespace {

const KMeansMethod kAllMethods[] = {KMeansMethod::Lloyd, KMeansMethod::Hamerly, KMeansMethod::KdTree};

// k well separated Gaussian blobs in `dimension` dimensions; labels in truth.
RowMatrix blobs(int k, int per_cluster, int dimension, double spread, uint64_t seed, Eigen::VectorXi& truth,
                RowMatrix& centres) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, spread);
  std::uniform_real_distribution<double> where(-10.0, 10.0);
  centres.resize(k, dimension);
  for (int c = 0; c < k; ++c)
    for (int j = 0; j < dimension; ++j) centres(c, j) = where(rng);
  RowMatrix points(k * per_cluster, dimension);
  truth.resize(k * per_cluster);
  for (int i = 0; i < points.rows(); ++i) {
    const int c = i % k;
    truth[i] = c;
    for (int j = 0; j < dimension; ++j) points(i, j) = centres(c, j) + noise(rng);
  }
  return points;
}

// Whether two labellings are the same partition up to renaming the clusters.
bool same_partition(const Eigen::VectorXi& a, const Eigen::VectorXi& b, int k) {
  std::vector<int> map(static_cast<size_t>(k), -1);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    int& m = map[static_cast<size_t>(a[i])];
    if (m == -1) m = b[i];
    if (m != b[i]) return false;
  }
  return true;
}

TEST(KMeans, RecoversKnownClustersWithEveryMethod) {
  for (int dimension : {2, 40}) {
    Eigen::VectorXi truth;
    RowMatrix centres;
    const RowMatrix points = blobs(5, 60, dimension, 0.3, 7, truth, centres);
    for (KMeansMethod method : kAllMethods) {
      KMeansOptions options;
      options.clusters = 5;
      options.restarts = 3;
      options.method = method;
      options.seed = 11;
      const KMeansResult result = kmeans(points, options);
      EXPECT_EQ(result.method, method);
      EXPECT_TRUE(result.converged);
      EXPECT_TRUE(same_partition(result.labels, truth, 5)) << to_string(method) << " d=" << dimension;
      // Every centroid lies near one true centre.
      for (int c = 0; c < 5; ++c) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int t = 0; t < 5; ++t) nearest = std::min(nearest, (result.centroids.row(c) - centres.row(t)).norm());
        EXPECT_LT(nearest, 0.2 * std::sqrt(dimension));
      }
      EXPECT_NEAR(result.inertia, inertia(points, result.centroids, result.labels, 1), 1e-9 * result.inertia);
    }
  }
}

TEST(KMeans, FindsTheOptimumOfExhaustiveAssignmentOnTinyData) {
  // 9 points, 3 clusters: all 3^9 labellings, the best one is the global optimum.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    RowMatrix points(9, 2);
    for (int i = 0; i < 9; ++i) points.row(i) << u(rng) + (i % 3) * 0.8, u(rng);
    double optimum = std::numeric_limits<double>::infinity();
    Eigen::VectorXi labels(9);
    for (int code = 0; code < 19683; ++code) {
      int c = code;
      std::vector<int> seen(3, 0);
      for (int i = 0; i < 9; ++i, c /= 3) seen[static_cast<size_t>(labels[i] = c % 3)] = 1;
      if (seen[0] + seen[1] + seen[2] < 3) continue;
      RowMatrix sums = RowMatrix::Zero(3, 2);
      Eigen::VectorXd counts = Eigen::VectorXd::Zero(3);
      for (int i = 0; i < 9; ++i) sums.row(labels[i]) += points.row(i), counts[labels[i]] += 1;
      optimum = std::min(optimum, inertia(points, detail::means(sums, counts), labels, 1));
    }
    for (KMeansMethod method : kAllMethods) {
      KMeansOptions options;
      options.clusters = 3;
      options.restarts = 20;
      options.tolerance = 0;
      options.method = method;
      options.seed = static_cast<uint64_t>(trial);
      EXPECT_NEAR(kmeans(points, options).inertia, optimum, 1e-12) << to_string(method) << " trial " << trial;
    }
  }
}

TEST(KMeans, AcceleratedSchemesReachLloydsFixedPoint) {
  Eigen::VectorXi truth;
  RowMatrix centres;
  // Overlapping blobs, so that many points change cluster along the way.
  for (int dimension : {3, 60}) {
    const RowMatrix points = blobs(8, 100, dimension, 4.0, 5, truth, centres);
    std::mt19937_64 rng(1);
    const Eigen::VectorXd norms = points.rowwise().squaredNorm();
    const RowMatrix initial = detail::kmeans_plus_plus(points, 8, 2, rng);
    detail::RunSettings settings;
    settings.max_iterations = 500;
    settings.threads = 2;
    const auto lloyd = detail::run_lloyd(points, norms, initial, settings);
    // Searched from arbitrary labels: the starting labelling only affects speed.
    const auto hamerly = detail::run_hamerly(points, norms, initial, Eigen::VectorXi::Zero(points.rows()), settings);
    const auto tree = detail::build_kdtree(points);
    const auto filtering = detail::run_kdtree(points, norms, *tree, initial, settings);
    EXPECT_TRUE(lloyd.converged);
    EXPECT_EQ(lloyd.labels, hamerly.labels);
    EXPECT_EQ(lloyd.labels, filtering.labels);
    EXPECT_NEAR(lloyd.inertia, hamerly.inertia, 1e-9 * lloyd.inertia);
    EXPECT_NEAR(lloyd.inertia, filtering.inertia, 1e-9 * lloyd.inertia);
  }
}

TEST(KMeans, DeterministicForASeedWhateverTheThreadCount) {
  Eigen::VectorXi truth;
  RowMatrix centres;
  // 3-D is seeded through blocks of neighbours, 30-D through the scan shared by all restarts.
  for (int dimension : {3, 30}) {
    const RowMatrix points = blobs(6, 500, dimension, 3.0, 9, truth, centres);
    for (KMeansMethod method : kAllMethods) {
      KMeansOptions options;
      options.clusters = 6;
      options.restarts = 4;
      options.method = method;
      options.seed = 42;
      options.threads = 1;
      const KMeansResult one = kmeans(points, options);
      options.threads = 3;
      const KMeansResult three = kmeans(points, options);
      EXPECT_EQ(one.labels, three.labels) << to_string(method) << " d=" << dimension;
      EXPECT_EQ(one.centroids, three.centroids);  // bit-identical
      EXPECT_EQ(one.inertia, three.inertia);
      EXPECT_EQ(one.best_restart, three.best_restart);
      options.seed = 43;
      const KMeansResult other = kmeans(points, options);
      EXPECT_TRUE(other.inertia != one.inertia || other.centroids != one.centroids);
    }
  }
}

TEST(KMeans, MoreRestartsNeverIncreaseInertia) {
  Eigen::VectorXi truth;
  RowMatrix centres;
  const RowMatrix points = blobs(10, 40, 5, 5.0, 2, truth, centres);
  KMeansOptions options;
  options.clusters = 10;
  options.seed = 5;
  options.restarts = 1;
  const double single = kmeans(points, options).inertia;
  options.restarts = 8;  // the first restart is the same run, the others can only improve on it
  EXPECT_LE(kmeans(points, options).inertia, single);
}

TEST(KMeans, RepairsEmptyClustersWithTheFarthestPoints) {
  RowMatrix points(6, 1);
  points << 0, 1, 2, 10, 11, 30;
  Eigen::VectorXi labels(6);
  labels << 0, 0, 0, 1, 1, 1;
  Eigen::VectorXd distance_sq(6);
  distance_sq << 1, 0, 1, 16, 9, 196;  // to centroids 1 and 14
  RowMatrix sums;
  Eigen::VectorXd counts;
  detail::cluster_sums(points, labels, 3, 1, sums, counts);
  EXPECT_EQ(counts[2], 0);
  EXPECT_EQ(detail::repair_empty_clusters(points, labels, distance_sq, sums, counts), 1);
  EXPECT_EQ(labels[5], 2);
  EXPECT_EQ(counts[1], 2);
  EXPECT_EQ(counts[2], 1);
  EXPECT_DOUBLE_EQ(sums(2, 0), 30);
  EXPECT_DOUBLE_EQ(sums(1, 0), 21);
}

TEST(KMeans, EveryClusterKeepsPointsOnDuplicatedData) {
  // Few distinct values, many copies: seeding and updates must still give k non-empty clusters.
  RowMatrix points(400, 2);
  for (int i = 0; i < 400; ++i) points.row(i) << i % 5, (i % 5) * 2;
  for (KMeansMethod method : kAllMethods) {
    KMeansOptions options;
    options.clusters = 5;
    options.method = method;
    const KMeansResult result = kmeans(points, options);
    EXPECT_NEAR(result.inertia, 0, 1e-9);
    for (int c = 0; c < 5; ++c) EXPECT_EQ((result.labels.array() == c).count(), 80);
  }
}

TEST(KMeans, RejectsBadInput) {
  RowMatrix points = RowMatrix::Random(20, 3);
  KMeansOptions options;
  options.clusters = 4;
  points(7, 2) = std::numeric_limits<double>::quiet_NaN();
  try {
    kmeans(points, options);
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("point 7 coordinate 2"), std::string::npos) << e.what();
  }
  RowMatrix few(20, 3);
  for (int i = 0; i < 20; ++i) few.row(i) << i % 3, 0, 0;  // three distinct rows
  try {
    kmeans(few, options);
    FAIL() << "4 clusters of 3 distinct points accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only 3 distinct points"), std::string::npos) << e.what();
  }
  options.clusters = 30;
  EXPECT_THROW(kmeans(RowMatrix::Random(20, 3), options), Error);
}

TEST(KMeans, StopsAtTheIterationCap) {
  Eigen::VectorXi truth;
  RowMatrix centres;
  const RowMatrix points = blobs(8, 100, 4, 6.0, 4, truth, centres);
  for (KMeansMethod method : kAllMethods) {
    KMeansOptions options;
    options.clusters = 8;
    options.restarts = 1;
    options.max_iterations = 2;
    options.tolerance = 0;
    options.method = method;
    const KMeansResult result = kmeans(points, options);
    EXPECT_EQ(result.iterations, 2);
    EXPECT_FALSE(result.converged);
  }
}

TEST(KMeans, AutomaticChoosesByDimension) {
  KMeansOptions options;
  options.clusters = 2;
  options.restarts = 1;
  EXPECT_EQ(kmeans(RowMatrix::Random(50, 3), options).method, KMeansMethod::KdTree);
  EXPECT_EQ(kmeans(RowMatrix::Random(50, 30), options).method, KMeansMethod::Hamerly);
}

}  // namespace
}  // namespace pipeline::cluster

namespace pipeline::cluster {
namespace {

// Plain greedy k-means++ with every distance computed, drawing random numbers in the same order.
RowMatrix plain_kmeans_plus_plus(const RowMatrix& points, int clusters, std::mt19937_64& rng) {
  const std::ptrdiff_t n = points.rows();
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(clusters)));
  RowMatrix centres(clusters, points.cols());
  centres.row(0) = points.row(std::uniform_int_distribution<std::ptrdiff_t>(0, n - 1)(rng));
  Eigen::VectorXd closest = (points.rowwise() - centres.row(0)).rowwise().squaredNorm();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int c = 1; c < clusters; ++c) {
    Eigen::VectorXd cumulative(n);
    std::partial_sum(closest.data(), closest.data() + n, cumulative.data());
    double best_potential = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_closest;
    for (int t = 0; t < trials; ++t) {
      const double target = unit(rng) * cumulative[n - 1];
      const std::ptrdiff_t i = std::min<std::ptrdiff_t>(
          std::upper_bound(cumulative.data(), cumulative.data() + n, target) - cumulative.data(), n - 1);
      const Eigen::VectorXd with = closest.cwiseMin((points.rowwise() - points.row(i)).rowwise().squaredNorm());
      if (with.sum() < best_potential) best_potential = with.sum(), best_closest = with, centres.row(c) = points.row(i);
    }
    closest = best_closest;
  }
  return centres;
}

TEST(KMeansPlusPlus, SkippingDistancesChangesNothing) {
  Eigen::VectorXi truth;
  RowMatrix centres;
  const RowMatrix points = blobs(12, 80, 20, 1.0, 6, truth, centres);
  for (uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 a(seed), b(seed);
    EXPECT_EQ(detail::kmeans_plus_plus(points, 12, 2, a), plain_kmeans_plus_plus(points, 12, b)) << seed;
  }
}

TEST(KMeansPlusPlus, KnowsEveryPointsNearestCentre) {
  // 3-D goes through blocks of neighbours (whole blocks skipped), 20-D through the full scan.
  for (int dimension : {3, 20}) {
    Eigen::VectorXi truth;
    RowMatrix centres;
    const RowMatrix points = blobs(12, 300, dimension, 2.0, 4, truth, centres);
    std::vector<std::mt19937_64> generators{std::mt19937_64(5), std::mt19937_64(6), std::mt19937_64(7)};
    const std::vector<detail::Seeds> seeds = detail::seed_restarts(points, 12, 2, generators, nullptr);
    ASSERT_EQ(seeds.size(), 3u);
    for (const detail::Seeds& s : seeds) {
      for (int c = 0; c < 12; ++c) {
        bool is_a_point = false;
        for (Eigen::Index i = 0; i < points.rows() && !is_a_point; ++i) is_a_point = points.row(i) == s.centres.row(c);
        EXPECT_TRUE(is_a_point) << "d=" << dimension << " centre " << c;
        for (int other = 0; other < c; ++other) EXPECT_NE(s.centres.row(c), s.centres.row(other));
      }
      for (Eigen::Index i = 0; i < points.rows(); ++i) {
        const double own = (points.row(i) - s.centres.row(s.nearest[i])).squaredNorm();
        const double nearest = (s.centres.rowwise() - points.row(i)).rowwise().squaredNorm().minCoeff();
        ASSERT_LE(own, nearest * (1 + 1e-12)) << "d=" << dimension << " point " << i;
      }
    }
    EXPECT_NE(seeds[0].centres, seeds[1].centres);
  }
}

}  // namespace
}  // namespace pipeline::cluster
