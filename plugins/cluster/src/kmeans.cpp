#include "kmeans.h"

#include "distance_kernels.h"
#include "kmeans_detail.h"
#include "parallel.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pipeline::cluster {

KMeansMethod parse_kmeans_method(const std::string& name) {
  if (name == "auto") return KMeansMethod::Automatic;
  if (name == "lloyd") return KMeansMethod::Lloyd;
  if (name == "hamerly") return KMeansMethod::Hamerly;
  if (name == "kdtree") return KMeansMethod::KdTree;
  throw Error(fmt::format("unknown k-means method '{}' (auto, lloyd, hamerly, kdtree)", name));
}

std::string to_string(KMeansMethod method) {
  switch (method) {
    case KMeansMethod::Automatic: return "auto";
    case KMeansMethod::Lloyd: return "lloyd";
    case KMeansMethod::Hamerly: return "hamerly";
    case KMeansMethod::KdTree: return "kdtree";
  }
  return "?";
}

double inertia(const RowMatrix& points, const RowMatrix& centroids, const Eigen::VectorXi& labels, unsigned threads) {
  std::vector<double> partial(block_count(points.rows(), detail::kBlock), 0.0);
  parallel_blocks(points.rows(), detail::kBlock, threads, [&](BlockRange r) {
    double sum = 0;
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) sum += squared_distance(points.row(i).data(), centroids.row(labels[i]).data(), points.cols());
    partial[r.index] = sum;
  });
  double total = 0;
  for (double p : partial) total += p;
  return total;
}

namespace {

void validate(const RowMatrix& points, const KMeansOptions& options) {
  if (options.clusters < 1) throw Error(fmt::format("k-means: clusters must be at least 1, got {}", options.clusters));
  if (options.restarts < 1) throw Error(fmt::format("k-means: restarts must be at least 1, got {}", options.restarts));
  if (options.max_iterations < 1)
    throw Error(fmt::format("k-means: max_iterations must be at least 1, got {}", options.max_iterations));
  if (points.rows() < options.clusters)
    throw Error(fmt::format("k-means: {} points, fewer than the {} clusters asked for", points.rows(), options.clusters));
  if (points.cols() < 1) throw Error("k-means: points have no coordinates");
}

// Mean per-feature variance (scikit-learn's scale for the tolerance), two passes in row order
// over a fixed number of chunks, so the result does not depend on the thread count.
double mean_feature_variance(const RowMatrix& points, unsigned threads) {
  constexpr std::ptrdiff_t kPartials = 16;
  const std::ptrdiff_t n = points.rows(), d = points.cols();
  const std::ptrdiff_t chunk = std::max<std::ptrdiff_t>(1, (n + kPartials - 1) / kPartials);
  std::vector<Eigen::RowVectorXd> sums(block_count(n, chunk), Eigen::RowVectorXd::Zero(d));
  parallel_blocks(n, chunk, threads, [&](BlockRange r) {
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) sums[r.index] += points.row(i);
  });
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(d);
  for (const auto& s : sums) mean += s;
  mean /= static_cast<double>(n);
  std::vector<double> squares(sums.size(), 0.0);
  parallel_blocks(n, chunk, threads, [&](BlockRange r) {
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) squares[r.index] += squared_distance(points.row(i).data(), mean.data(), d);
  });
  double total = 0;
  for (double s : squares) total += s;
  return total / static_cast<double>(n * d);
}

// A NaN or infinity anywhere makes the variance non-finite: only then are the points scanned.
void check_finite(const RowMatrix& points, double variance) {
  if (std::isfinite(variance)) return;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (Eigen::Index j = 0; j < points.cols(); ++j)
      if (!std::isfinite(points(i, j))) throw Error(fmt::format("k-means: point {} coordinate {} is {}", i, j, points(i, j)));
  throw Error("k-means: coordinates too large, their squares overflow");
}

}  // namespace

KMeansResult kmeans(const RowMatrix& points, const KMeansOptions& options) {
  validate(points, options);
  KMeansMethod method = options.method;
  if (method == KMeansMethod::Automatic)
    method = points.cols() <= options.kdtree_max_dimension ? KMeansMethod::KdTree : KMeansMethod::Hamerly;

  detail::RunSettings settings;
  settings.threads = std::max(1u, options.threads);
  // scikit-learn's convention: the tolerance is relative to the data's mean per-feature variance.
  const double variance = mean_feature_variance(points, settings.threads);
  check_finite(points, variance);
  const Eigen::VectorXd point_norms = points.rowwise().squaredNorm();
  settings.max_iterations = options.max_iterations;
  settings.shift_tolerance = options.tolerance * variance;
  settings.check_cancelled = options.check_cancelled ? &options.check_cancelled : nullptr;

  std::shared_ptr<const detail::KdTree> tree;
  if (method == KMeansMethod::KdTree) tree = detail::build_kdtree(points);

  // One seed per restart, drawn up front: restart r is the same whatever the others do.
  std::mt19937_64 master(options.seed);
  std::vector<uint64_t> seeds(static_cast<size_t>(options.restarts));
  for (auto& s : seeds) s = master();

  KMeansResult best;
  best.method = method;
  for (int r = 0; r < options.restarts; ++r) {
    std::mt19937_64 rng(seeds[static_cast<size_t>(r)]);
    Eigen::VectorXi nearest_seed;
    RowMatrix initial = detail::kmeans_plus_plus(points, options.clusters, settings.threads, rng, &nearest_seed);
    detail::RunResult run;
    switch (method) {
      case KMeansMethod::Lloyd: run = detail::run_lloyd(points, point_norms, std::move(initial), settings); break;
      case KMeansMethod::Hamerly: run = detail::run_hamerly(points, point_norms, std::move(initial), nearest_seed, settings); break;
      default: run = detail::run_kdtree(points, point_norms, *tree, std::move(initial), settings); break;
    }
    best.empty_cluster_repairs += run.repairs;
    if (r == 0 || run.inertia < best.inertia) {
      best.centroids = std::move(run.centroids);
      best.labels = std::move(run.labels);
      best.inertia = run.inertia;
      best.iterations = run.iterations;
      best.converged = run.converged;
      best.best_restart = r;
    }
    if (options.progress) options.progress(static_cast<double>(r + 1) / options.restarts);
  }
  return best;
}

}  // namespace pipeline::cluster
