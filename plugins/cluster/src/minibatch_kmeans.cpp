#include "minibatch_kmeans.h"

#include "kmeans_detail.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

namespace pipeline::cluster {
namespace {

RowMatrix rows_of(const RowMatrix& points, const std::vector<std::ptrdiff_t>& rows) {
  RowMatrix out(static_cast<Eigen::Index>(rows.size()), points.cols());
  for (size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = points.row(rows[r]);
  return out;
}

std::vector<std::ptrdiff_t> sample_rows(std::ptrdiff_t n, std::ptrdiff_t count, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::ptrdiff_t> pick(0, n - 1);
  std::vector<std::ptrdiff_t> rows(static_cast<size_t>(count));
  for (auto& r : rows) r = pick(rng);
  return rows;
}

}  // namespace

MiniBatchResult minibatch_kmeans(const RowMatrix& points, const MiniBatchOptions& options) {
  if (options.batch_size < 1 || options.max_steps < 1 || options.restarts < 1 || options.patience < 1)
    throw Error("mini-batch k-means: batch_size, max_steps, restarts and patience must be at least 1");
  // Seeding below also refuses data with fewer distinct points than clusters.
  if (points.rows() < options.clusters)
    throw Error(fmt::format("mini-batch k-means: {} points, fewer than the {} clusters asked for", points.rows(),
                            options.clusters));
  if (!points.allFinite()) throw Error("mini-batch k-means: the points contain NaN or infinite values");

  const std::ptrdiff_t n = points.rows();
  const int k = options.clusters;
  std::mt19937_64 rng(options.seed);
  const Eigen::VectorXd norms = points.rowwise().squaredNorm();

  // Seedings on a sample, judged on another sample (scikit-learn's scheme).
  const std::ptrdiff_t init_size = std::min<std::ptrdiff_t>(n, std::max<std::ptrdiff_t>(3 * options.batch_size, 3 * k));
  const RowMatrix validation = rows_of(points, sample_rows(n, init_size, rng));
  const Eigen::VectorXd validation_norms = validation.rowwise().squaredNorm();
  RowMatrix centroids;
  double best_validation = std::numeric_limits<double>::infinity();
  for (int r = 0; r < options.restarts; ++r) {
    const RowMatrix sample = rows_of(points, sample_rows(n, init_size, rng));
    const RowMatrix seeded = detail::kmeans_plus_plus(sample, k, options.threads, rng);
    Eigen::VectorXi labels;
    Eigen::VectorXd d2;
    detail::assign_all(validation, validation_norms, seeded, options.threads, labels, d2);
    if (d2.sum() < best_validation) best_validation = d2.sum(), centroids = seeded;
  }

  MiniBatchResult result;
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
  double smoothed = -1, best_smoothed = std::numeric_limits<double>::infinity();
  int since_improvement = 0;
  const double alpha = std::min(1.0, 2.0 * options.batch_size / static_cast<double>(n + 1));
  for (result.steps = 1; result.steps <= options.max_steps; ++result.steps) {
    if (options.check_cancelled) options.check_cancelled();
    const std::vector<std::ptrdiff_t> rows = sample_rows(n, std::min<std::ptrdiff_t>(options.batch_size, n), rng);
    const RowMatrix batch = rows_of(points, rows);
    Eigen::VectorXd batch_norms(batch.rows());
    for (size_t r = 0; r < rows.size(); ++r) batch_norms[static_cast<Eigen::Index>(r)] = norms[rows[r]];
    Eigen::VectorXi labels;
    Eigen::VectorXd d2;
    detail::assign_all(batch, batch_norms, centroids, options.threads, labels, d2);
    // Per-centroid learning rate 1 / (points seen so far): each centroid is the running mean.
    for (Eigen::Index i = 0; i < batch.rows(); ++i) {
      const int c = labels[i];
      counts[c] += 1;
      centroids.row(c) += (batch.row(i) - centroids.row(c)) / counts[c];
    }
    const double batch_inertia = d2.sum() / static_cast<double>(batch.rows());
    smoothed = smoothed < 0 ? batch_inertia : (1 - alpha) * smoothed + alpha * batch_inertia;
    if (smoothed < best_smoothed) {
      best_smoothed = smoothed;
      since_improvement = 0;
    } else if (++since_improvement >= options.patience) {
      result.converged = true;
      break;
    }
  }
  result.steps = std::min(result.steps, options.max_steps);

  // Labels of all points; a centroid no point is nearest to is refilled with the farthest one.
  Eigen::VectorXd d2;
  detail::assign_all(points, norms, centroids, options.threads, result.labels, d2);
  RowMatrix sums;
  Eigen::VectorXd sizes;
  detail::cluster_sums(points, result.labels, k, options.threads, sums, sizes);
  std::vector<int> empty;
  for (int c = 0; c < k; ++c)
    if (sizes[c] == 0) empty.push_back(c);
  if (!empty.empty()) {
    detail::repair_empty_clusters(points, result.labels, d2, sums, sizes);
    for (int c : empty) centroids.row(c) = sums.row(c);  // the single point it was given
  }
  result.centroids = std::move(centroids);
  result.inertia = inertia(points, result.centroids, result.labels, options.threads);
  return result;
}

}  // namespace pipeline::cluster
