#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/error.h>
#include <pipe/parallel.h>

#include <cblas.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace pipeline::cluster::detail {

void squared_distances(const RowMatrix& points, const Eigen::VectorXd& point_norms, std::ptrdiff_t begin,
                       std::ptrdiff_t end, const RowMatrix& centroids, const Eigen::VectorXd& centroid_norms,
                       RowMatrix& out) {
  const int rows = static_cast<int>(end - begin), k = static_cast<int>(centroids.rows()),
            d = static_cast<int>(points.cols());
  out.resize(rows, k);
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, rows, k, d, -2.0, points.data() + begin * points.cols(), d,
              centroids.data(), d, 0.0, out.data(), k);
  out.colwise() += point_norms.segment(begin, rows);
  out.rowwise() += centroid_norms.transpose();
  out = out.cwiseMax(0.0);
}

void assign_all(const RowMatrix& points, const Eigen::VectorXd& point_norms, const RowMatrix& centroids,
                unsigned threads, Eigen::VectorXi& labels, Eigen::VectorXd& distance_sq) {
  const std::ptrdiff_t n = points.rows();
  labels.resize(n);
  distance_sq.resize(n);
  const std::ptrdiff_t d = points.cols();
  if (d < kWideRow) {
    // In a few dimensions a direct loop costs less than the product and its n x k result.
    parallel_blocks(n, kBlock, threads, [&](BlockRange r) {
      for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
        int best = 0;
        double best_d2 = std::numeric_limits<double>::infinity();
        for (int j = 0; j < centroids.rows(); ++j) {
          const double d2 = squared_distance(points.row(i).data(), centroids.row(j).data(), d);
          if (d2 < best_d2) best_d2 = d2, best = j;
        }
        labels[i] = best;
        distance_sq[i] = best_d2;
      }
    });
    return;
  }
  const Eigen::VectorXd centroid_norms = centroids.rowwise().squaredNorm();
  // The product runs on the BLAS library's own threads; the per-row minimum on ours.
  constexpr std::ptrdiff_t kRowsPerProduct = 8192;
  RowMatrix d2;
  for (std::ptrdiff_t begin = 0; begin < n; begin += kRowsPerProduct) {
    const std::ptrdiff_t end = std::min(n, begin + kRowsPerProduct);
    squared_distances(points, point_norms, begin, end, centroids, centroid_norms, d2);
    parallel_blocks(end - begin, kBlock, threads, [&](BlockRange r) {
      for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
        Eigen::Index best;
        distance_sq[begin + i] = d2.row(i).minCoeff(&best);
        labels[begin + i] = static_cast<int>(best);
      }
    });
  }
}

void cluster_sums(const RowMatrix& points, const Eigen::VectorXi& labels, int clusters, unsigned threads,
                  RowMatrix& sums, Eigen::VectorXd& counts) {
  // A fixed number of partial sums (independent of the thread count) keeps results identical.
  constexpr std::size_t kPartials = 16;
  const std::ptrdiff_t n = points.rows();
  const std::ptrdiff_t chunk = std::max<std::ptrdiff_t>(1, (n + kPartials - 1) / kPartials);
  const std::size_t partials = block_count(n, chunk);
  std::vector<RowMatrix> partial_sums(partials, RowMatrix::Zero(clusters, points.cols()));
  std::vector<Eigen::VectorXd> partial_counts(partials, Eigen::VectorXd::Zero(clusters));
  parallel_blocks(n, chunk, threads, [&](BlockRange r) {
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) {
      partial_sums[r.index].row(labels[i]) += points.row(i);
      partial_counts[r.index][labels[i]] += 1;
    }
  });
  sums = RowMatrix::Zero(clusters, points.cols());
  counts = Eigen::VectorXd::Zero(clusters);
  for (std::size_t p = 0; p < partials; ++p) {
    sums += partial_sums[p];
    counts += partial_counts[p];
  }
}

int repair_empty_clusters(const RowMatrix& points, Eigen::VectorXi& labels, Eigen::VectorXd& distance_sq,
                          RowMatrix& sums, Eigen::VectorXd& counts) {
  std::vector<int> empty;
  for (int j = 0; j < counts.size(); ++j)
    if (counts[j] == 0) empty.push_back(j);
  if (empty.empty()) return 0;
  std::vector<std::ptrdiff_t> order(static_cast<size_t>(points.rows()));
  std::iota(order.begin(), order.end(), 0);
  // Farthest first; index order breaks ties so that the repair is deterministic.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::ptrdiff_t a, std::ptrdiff_t b) { return distance_sq[a] > distance_sq[b]; });
  size_t next = 0;
  for (int j : empty) {
    while (next < order.size() && counts[labels[order[next]]] <= 1) ++next;
    if (next == order.size()) throw Error("k-means: cannot refill an empty cluster, too few points");
    const std::ptrdiff_t i = order[next++];
    const int from = labels[i];
    sums.row(from) -= points.row(i);
    counts[from] -= 1;
    sums.row(j) = points.row(i);
    counts[j] = 1;
    labels[i] = j;
    distance_sq[i] = 0;
  }
  return static_cast<int>(empty.size());
}

RowMatrix means(const RowMatrix& sums, const Eigen::VectorXd& counts) {
  return counts.cwiseInverse().asDiagonal() * sums;
}

void finish(const RowMatrix& points, const Eigen::VectorXd& point_norms, unsigned threads, RunResult& run) {
  Eigen::VectorXd distance_sq;
  assign_all(points, point_norms, run.centroids, threads, run.labels, distance_sq);
  run.inertia = inertia(points, run.centroids, run.labels, threads);
}

}  // namespace pipeline::cluster::detail
