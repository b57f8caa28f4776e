// Building blocks shared by the K-means iteration schemes; not part of the plugin's interface.
#pragma once

#include "kmeans.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <random>
#include <vector>

namespace pipeline::cluster::detail {

// Points per block of the parallel loops: large enough to amortise a matrix product, small
// enough to balance two to sixteen threads.
constexpr std::ptrdiff_t kBlock = 256;

// Squared distances of rows [begin, end) of `points` to every centroid, through one BLAS
// product: |x|^2 - 2 x.c + |c|^2, clamped at zero. Result is (end - begin) x k.
void squared_distances(const RowMatrix& points, const Eigen::VectorXd& point_norms, std::ptrdiff_t begin,
                       std::ptrdiff_t end, const RowMatrix& centroids, const Eigen::VectorXd& centroid_norms,
                       RowMatrix& out);

// Assigns every point to its nearest centroid. Fills labels and the squared distance to it.
void assign_all(const RowMatrix& points, const Eigen::VectorXd& point_norms, const RowMatrix& centroids,
                unsigned threads, Eigen::VectorXi& labels, Eigen::VectorXd& distance_sq);

// Per-cluster coordinate sums and counts of the labelled points, reduced in block order.
void cluster_sums(const RowMatrix& points, const Eigen::VectorXi& labels, int clusters, unsigned threads,
                  RowMatrix& sums, Eigen::VectorXd& counts);

// Gives every empty cluster a point: the ones farthest from their centroid (by `distance_sq`),
// taken from clusters that keep at least one point. Updates labels, sums and counts, and sets
// distance_sq of moved points to zero. Returns how many clusters were repaired.
int repair_empty_clusters(const RowMatrix& points, Eigen::VectorXi& labels, Eigen::VectorXd& distance_sq,
                          RowMatrix& sums, Eigen::VectorXd& counts);

// Centroids = sums / counts (every count must be positive).
RowMatrix means(const RowMatrix& sums, const Eigen::VectorXd& counts);

// Greedy k-means++ (Arthur & Vassilvitskii 2007, with 2 + log k local trials per centre as in
// scikit-learn), with distances the triangle inequality rules out skipped. When `nearest` is
// given, it receives the index of every point's nearest centre, known along the way. Throws
// pipeline::Error when fewer than k distinct points exist.
RowMatrix kmeans_plus_plus(const RowMatrix& points, int clusters, unsigned threads, std::mt19937_64& rng,
                           Eigen::VectorXi* nearest = nullptr);

// The initial centres of one restart and every point's nearest one among them.
struct Seeds {
  RowMatrix centres;
  Eigen::VectorXi nearest;
};

// Greedy k-means++ for several restarts, restart r drawing from rngs[r]; the same centres as
// kmeans_plus_plus with that generator, at a fraction of the memory traffic.
std::vector<Seeds> seed_restarts(const RowMatrix& points, int clusters, unsigned threads,
                                 std::vector<std::mt19937_64>& rngs, const std::function<void()>* check_cancelled);

// The same for points of fewer than kWideRow coordinates, pruning whole blocks of nearby points;
// the draws are the same in distribution, not in order (seed_restarts calls it).
std::vector<Seeds> seed_restarts_in_blocks(const RowMatrix& points, int clusters, unsigned threads,
                                           std::vector<std::mt19937_64>& rngs,
                                           const std::function<void()>* check_cancelled);

// One restart from the given initial centroids.
struct RunResult {
  RowMatrix centroids;
  Eigen::VectorXi labels;
  double inertia = 0;
  int iterations = 0;
  bool converged = false;
  int repairs = 0;
};

struct RunSettings {
  int max_iterations = 300;
  double shift_tolerance = 0;  // absolute, on the summed squared centroid shift
  unsigned threads = 1;
  const std::function<void()>* check_cancelled = nullptr;
  // Whether the run must label every point; kmeans() labels only the best restart's when the
  // scheme knows its inertia without labels (the kd-tree's node sums).
  bool labels = true;
};

RunResult run_lloyd(const RowMatrix& points, const Eigen::VectorXd& point_norms, RowMatrix centroids,
                    const RunSettings& settings);
// start_labels: any labelling to search from; the nearest initial centroid makes it fast.
RunResult run_hamerly(const RowMatrix& points, const Eigen::VectorXd& point_norms, RowMatrix centroids,
                      const Eigen::VectorXi& start_labels, const RunSettings& settings);

class KdTree;
// The kd-tree is built once per fit and shared by the restarts.
std::shared_ptr<const KdTree> build_kdtree(const RowMatrix& points);
RunResult run_kdtree(const RowMatrix& points, const Eigen::VectorXd& point_norms, const KdTree& tree,
                     RowMatrix centroids, const RunSettings& settings);

// Final E-step shared by all schemes: labels consistent with the returned centroids.
void finish(const RowMatrix& points, const Eigen::VectorXd& point_norms, unsigned threads, RunResult& run);

}  // namespace pipeline::cluster::detail
