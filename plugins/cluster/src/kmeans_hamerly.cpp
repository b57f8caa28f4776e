// Hamerly's exact accelerated K-means (G. Hamerly, "Making k-means even faster", SDM 2010).
// Per point an upper bound u on the distance to its centroid and a lower bound l on the distance
// to every other centroid; a point whose u is below max(l, half the distance from its centroid to
// the nearest other one) cannot change cluster and costs nothing. When centroids move by p_j, u
// grows by p_{a(i)} and l shrinks by the largest other movement, so the bounds stay valid.
//
// A point the bounds cannot settle is searched against the other centroids one distance at a
// time, skipping every centroid c_j at least 2u from its own (the triangle inequality puts c_j
// at least u from the point: Elkan 2003, lemma 1). With force frames of a few thousand
// coordinates that leaves a handful of the k distances a matrix product would compute.
// Centroid sums are updated incrementally from the points that changed cluster.
#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::cluster::detail {
namespace {

struct Move {
  std::ptrdiff_t point;
  int from, to;
};

// Distances between every pair of centroids.
RowMatrix centroid_distances(const RowMatrix& centroids) {
  const int k = static_cast<int>(centroids.rows());
  RowMatrix between = RowMatrix::Zero(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b)
      between(a, b) = between(b, a) =
          std::sqrt(squared_distance(centroids.row(a).data(), centroids.row(b).data(), centroids.cols()));
  return between;
}

class Bounds {
 public:
  Bounds(const RowMatrix& points, const RowMatrix& centroids, const RowMatrix& between, Eigen::VectorXi& labels,
         Eigen::VectorXd& upper, Eigen::VectorXd& lower)
      : points_(points), centroids_(centroids), between_(between), labels_(labels), upper_(upper), lower_(lower) {}

  // The nearest centroid of point i, given u, its exact distance to its labelled centroid.
  // Leaves exact upper and valid lower bounds for the point.
  int search(std::ptrdiff_t i, double u) const {
    const std::ptrdiff_t d = points_.cols();
    const int a = labels_[i];
    const double* x = points_.row(i).data();
    int best = a;
    double best_distance = u, second = std::numeric_limits<double>::infinity();
    for (int j = 0; j < centroids_.rows(); ++j) {
      if (j == a) continue;
      const double apart = between_(a, j);
      if (apart >= 2 * u) {
        second = std::min(second, apart - u);  // |x - c_j| >= |c_a - c_j| - |x - c_a|
        continue;
      }
      const double distance = std::sqrt(squared_distance(x, centroids_.row(j).data(), d));
      if (distance < best_distance) {
        second = std::min(second, best_distance);
        best_distance = distance, best = j;
      } else {
        second = std::min(second, distance);
      }
    }
    upper_[i] = best_distance;
    lower_[i] = second;
    return best;
  }

  double distance_to_own(std::ptrdiff_t i) const {
    return std::sqrt(squared_distance(points_.row(i).data(), centroids_.row(labels_[i]).data(), points_.cols()));
  }

 private:
  const RowMatrix& points_;
  const RowMatrix& centroids_;
  const RowMatrix& between_;
  Eigen::VectorXi& labels_;
  Eigen::VectorXd& upper_;
  Eigen::VectorXd& lower_;
};

}  // namespace

RunResult run_hamerly(const RowMatrix& points, const Eigen::VectorXd& point_norms, RowMatrix centroids,
                      const Eigen::VectorXi& start_labels, const RunSettings& settings) {
  RunResult run;
  const std::ptrdiff_t n = points.rows();
  const int k = static_cast<int>(centroids.rows());
  if (k == 1) return run_lloyd(points, point_norms, std::move(centroids), settings);

  Eigen::VectorXi labels = start_labels;
  Eigen::VectorXd upper(n), lower(n);
  RowMatrix between = centroid_distances(centroids);
  const Bounds bounds(points, centroids, between, labels, upper, lower);
  // Initial assignment: the search from the given labels (any labels are correct; the nearest
  // seed, which k-means++ already knows, makes the search short).
  parallel_blocks(n, kBlock, settings.threads, [&](BlockRange r) {
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) labels[i] = bounds.search(i, bounds.distance_to_own(i));
  });
  RowMatrix sums;
  Eigen::VectorXd counts;
  cluster_sums(points, labels, k, settings.threads, sums, counts);

  std::vector<std::vector<Move>> moves(block_count(n, kBlock));
  for (run.iterations = 1;; ++run.iterations) {
    if (settings.check_cancelled && *settings.check_cancelled) (*settings.check_cancelled)();
    if ((counts.array() == 0).any()) {
      Eigen::VectorXd distance_sq = upper.array().square();
      run.repairs += repair_empty_clusters(points, labels, distance_sq, sums, counts);
      for (std::ptrdiff_t i = 0; i < n; ++i)
        if (distance_sq[i] == 0) upper[i] = lower[i] = 0;  // moved points: recheck next pass
    }
    RowMatrix updated = means(sums, counts);
    const Eigen::VectorXd movement = (updated - centroids).rowwise().norm();
    centroids = std::move(updated);
    const bool centroids_settled = movement.squaredNorm() <= settings.shift_tolerance;
    Eigen::Index fastest;
    const double max_move = movement.maxCoeff(&fastest);
    double second_move = 0;
    for (int j = 0; j < k; ++j)
      if (j != fastest) second_move = std::max(second_move, movement[j]);
    between = centroid_distances(centroids);
    Eigen::VectorXd separation(k);  // half the distance to the nearest other centroid
    for (int a = 0; a < k; ++a) {
      between(a, a) = std::numeric_limits<double>::infinity();
      separation[a] = 0.5 * between.row(a).minCoeff();
      between(a, a) = 0;
    }

    // Assignment against the moved centroids; labels stay consistent with the returned ones.
    parallel_blocks(n, kBlock, settings.threads, [&](BlockRange r) {
      std::vector<Move>& block_moves = moves[r.index];
      block_moves.clear();
      for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
        const int a = labels[i];
        upper[i] += movement[a];
        lower[i] -= (a == fastest) ? second_move : max_move;
        const double bound = std::max(separation[a], lower[i]);
        if (upper[i] <= bound) continue;
        upper[i] = bounds.distance_to_own(i);
        if (upper[i] <= bound) continue;
        const int best = bounds.search(i, upper[i]);
        if (best != a) block_moves.push_back({i, a, best});
      }
    });
    // Applied in point order, so the sums do not depend on the thread schedule.
    size_t changed = 0;
    for (const auto& block_moves : moves)
      for (const Move& m : block_moves) {
        labels[m.point] = m.to;
        sums.row(m.from) -= points.row(m.point);
        sums.row(m.to) += points.row(m.point);
        counts[m.from] -= 1;
        counts[m.to] += 1;
        ++changed;
      }
    if (centroids_settled || changed == 0) {
      run.converged = true;
      break;
    }
    if (run.iterations == settings.max_iterations) break;
  }
  run.labels = std::move(labels);
  run.centroids = std::move(centroids);
  run.inertia = inertia(points, run.centroids, run.labels, settings.threads);
  return run;
}

}  // namespace pipeline::cluster::detail
