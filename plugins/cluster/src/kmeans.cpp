#include "kmeans.h"

#include "distance_kernels.h"
#include "kmeans_detail.h"
#include "parallel.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <random>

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
  if (!points.allFinite()) {
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      for (Eigen::Index j = 0; j < points.cols(); ++j)
        if (!std::isfinite(points(i, j)))
          throw Error(fmt::format("k-means: point {} coordinate {} is {}", i, j, points(i, j)));
  }
}

}  // namespace

KMeansResult kmeans(const RowMatrix& points, const KMeansOptions& options) {
  validate(points, options);
  KMeansMethod method = options.method;
  if (method == KMeansMethod::Automatic)
    method = points.cols() <= options.kdtree_max_dimension ? KMeansMethod::KdTree : KMeansMethod::Hamerly;

  const Eigen::VectorXd point_norms = points.rowwise().squaredNorm();
  // scikit-learn's convention: the tolerance is relative to the data's mean per-feature variance.
  const Eigen::RowVectorXd mean = points.colwise().mean();  // evaluated once, not per row
  const double variance =
      (points.rowwise() - mean).colwise().squaredNorm().mean() / static_cast<double>(points.rows());
  detail::RunSettings settings;
  settings.max_iterations = options.max_iterations;
  settings.shift_tolerance = options.tolerance * variance;
  settings.threads = std::max(1u, options.threads);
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
    RowMatrix initial = detail::kmeans_plus_plus(points, options.clusters, settings.threads, rng);
    detail::RunResult run;
    switch (method) {
      case KMeansMethod::Lloyd: run = detail::run_lloyd(points, point_norms, std::move(initial), settings); break;
      case KMeansMethod::Hamerly: run = detail::run_hamerly(points, point_norms, std::move(initial), settings); break;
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
