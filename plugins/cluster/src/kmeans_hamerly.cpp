// Hamerly's exact accelerated K-means (G. Hamerly, "Making k-means even faster", SDM 2010).
// Per point an upper bound u on the distance to its centroid and a lower bound l on the distance
// to every other centroid; a point whose u is below max(l, half the distance from its centroid to
// the nearest other one) cannot change cluster and costs nothing. When centroids move by p_j, u
// grows by p_{a(i)} and l shrinks by the largest other movement, so the bounds stay valid.
// Centroid sums are updated incrementally from the points that changed cluster.
#include "distance_kernels.h"
#include "kmeans_detail.h"
#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::cluster::detail {
namespace {

struct Move {
  std::ptrdiff_t point;
  int from, to;
};

// Half the distance from every centroid to its nearest other centroid.
Eigen::VectorXd half_separation(const RowMatrix& centroids) {
  const int k = static_cast<int>(centroids.rows());
  Eigen::VectorXd s = Eigen::VectorXd::Constant(k, std::numeric_limits<double>::infinity());
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const double d = 0.5 * std::sqrt(squared_distance(centroids.row(a).data(), centroids.row(b).data(), centroids.cols()));
      s[a] = std::min(s[a], d);
      s[b] = std::min(s[b], d);
    }
  return s;
}

}  // namespace

RunResult run_hamerly(const RowMatrix& points, const Eigen::VectorXd& point_norms, RowMatrix centroids,
                      const RunSettings& settings) {
  RunResult run;
  const std::ptrdiff_t n = points.rows();
  const int k = static_cast<int>(centroids.rows());
  if (k == 1) return run_lloyd(points, point_norms, std::move(centroids), settings);

  // Initial assignment with all distances, through the matrix product.
  Eigen::VectorXi labels(n);
  Eigen::VectorXd upper(n), lower(n);
  {
    const Eigen::VectorXd centroid_norms = centroids.rowwise().squaredNorm();
    RowMatrix d2;
    squared_distances(points, point_norms, 0, n, centroids, centroid_norms, d2);
    parallel_blocks(n, kBlock, settings.threads, [&](BlockRange r) {
      for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
        Eigen::Index best;
        d2.row(i).minCoeff(&best);
        double second = std::numeric_limits<double>::infinity();
        for (int j = 0; j < k; ++j)
          if (j != best) second = std::min(second, d2(i, j));
        labels[i] = static_cast<int>(best);
        upper[i] = std::sqrt(squared_distance(points.row(i).data(), centroids.row(best).data(), points.cols()));
        // The product loses about eps * (|x|^2 + |c|^2) to cancellation; keep the bound valid.
        const double slack = 1e-12 * (point_norms[i] + centroid_norms.maxCoeff());
        lower[i] = std::sqrt(std::max(0.0, second - slack));
      }
    });
  }
  RowMatrix sums;
  Eigen::VectorXd counts;
  cluster_sums(points, labels, k, settings.threads, sums, counts);

  // Unsettled points are gathered kGather at a time; kGather is a multiple of kBlock, so the move
  // lists of one gather fill consecutive slots of `moves`.
  constexpr std::ptrdiff_t kGather = 32 * kBlock;
  const size_t blocks = block_count(n, kBlock);
  std::vector<std::vector<std::ptrdiff_t>> pending(blocks);
  std::vector<std::vector<Move>> moves(blocks);
  std::vector<size_t> move_counts(blocks, 0);
  RowMatrix gathered, d2;
  Eigen::VectorXd gathered_norms;
  for (run.iterations = 1; run.iterations <= settings.max_iterations; ++run.iterations) {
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
    const double shift = movement.squaredNorm();
    if (shift <= settings.shift_tolerance) {
      run.converged = true;
      break;
    }
    Eigen::Index fastest;
    const double max_move = movement.maxCoeff(&fastest);
    double second_move = 0;
    for (int j = 0; j < k; ++j)
      if (j != fastest) second_move = std::max(second_move, movement[j]);
    const Eigen::VectorXd separation = half_separation(centroids);

    // Pass 1: update the bounds; points they cannot settle wait for pass 2.
    parallel_blocks(n, kBlock, settings.threads, [&](BlockRange r) {
      std::vector<std::ptrdiff_t>& block_pending = pending[r.index];
      block_pending.clear();
      for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
        const int a = labels[i];
        upper[i] += movement[a];
        lower[i] -= (a == fastest) ? second_move : max_move;
        const double bound = std::max(separation[a], lower[i]);
        if (upper[i] <= bound) continue;
        upper[i] = std::sqrt(squared_distance(points.row(i).data(), centroids.row(a).data(), points.cols()));
        if (upper[i] <= bound) continue;
        block_pending.push_back(i);
      }
    });
    // Pass 2: the unsettled points against all centroids, gathered into one matrix product.
    std::vector<std::ptrdiff_t> unsettled;
    for (const auto& block_pending : pending) unsettled.insert(unsettled.end(), block_pending.begin(), block_pending.end());
    const Eigen::VectorXd centroid_norms = centroids.rowwise().squaredNorm();
    const double largest_centroid_norm = centroid_norms.maxCoeff();
    for (size_t& m : move_counts) m = 0;
    for (std::ptrdiff_t begin = 0; begin < static_cast<std::ptrdiff_t>(unsettled.size()); begin += kGather) {
      const std::ptrdiff_t end = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(unsettled.size()), begin + kGather);
      const std::ptrdiff_t first = unsettled[static_cast<size_t>(begin)];
      const std::ptrdiff_t span = unsettled[static_cast<size_t>(end - 1)] - first + 1;
      // Mostly unsettled stretches are multiplied in place; copying them would cost more than
      // the distances to the few settled points among them.
      const bool in_place = 2 * (end - begin) >= span;
      if (in_place) {
        squared_distances(points, point_norms, first, first + span, centroids, centroid_norms, d2);
      } else {
        gathered.resize(end - begin, points.cols());
        gathered_norms.resize(end - begin);
        parallel_blocks(end - begin, kBlock, settings.threads, [&](BlockRange r) {
          for (std::ptrdiff_t g = r.begin; g < r.end; ++g) {
            gathered.row(g) = points.row(unsettled[static_cast<size_t>(begin + g)]);
            gathered_norms[g] = point_norms[unsettled[static_cast<size_t>(begin + g)]];
          }
        });
        squared_distances(gathered, gathered_norms, 0, end - begin, centroids, centroid_norms, d2);
      }
      parallel_blocks(end - begin, kBlock, settings.threads, [&](BlockRange r) {
        std::vector<Move>& block_moves = moves[static_cast<size_t>(begin / kBlock) + r.index];
        block_moves.clear();
        for (std::ptrdiff_t g = r.begin; g < r.end; ++g) {
          const std::ptrdiff_t i = unsettled[static_cast<size_t>(begin + g)];
          const std::ptrdiff_t row = in_place ? i - first : g;
          Eigen::Index best;
          d2.row(row).minCoeff(&best);
          double second = std::numeric_limits<double>::infinity();
          for (int j = 0; j < k; ++j)
            if (j != best) second = std::min(second, d2(row, j));
          upper[i] = std::sqrt(squared_distance(points.row(i).data(), centroids.row(best).data(), points.cols()));
          lower[i] = std::sqrt(std::max(0.0, second - 1e-12 * (point_norms[i] + largest_centroid_norm)));
          if (best != labels[i]) block_moves.push_back({i, labels[i], static_cast<int>(best)});
        }
        move_counts[static_cast<size_t>(begin / kBlock) + r.index] = block_moves.size();
      });
    }
    // Applied in point order, so the sums do not depend on the thread schedule.
    size_t changed = 0;
    for (size_t b = 0; b < moves.size(); ++b)
      for (size_t c = 0; c < move_counts[b]; ++c) {
        const Move& m = moves[b][c];
        labels[m.point] = m.to;
        sums.row(m.from) -= points.row(m.point);
        sums.row(m.to) += points.row(m.point);
        counts[m.from] -= 1;
        counts[m.to] += 1;
        ++changed;
      }
    if (changed == 0) {
      run.converged = true;
      break;
    }
  }
  run.iterations = std::min(run.iterations, settings.max_iterations);
  run.centroids = std::move(centroids);
  finish(points, point_norms, settings.threads, run);
  return run;
}

}  // namespace pipeline::cluster::detail
