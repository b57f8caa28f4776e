#include "kmeans.h"

#include "distance_kernels.h"
#include "kmeans_detail.h"

#include <pipe/error.h>
#include <pipe/parallel.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>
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

  std::shared_ptr<const detail::KdTree> tree;
  if (method == KMeansMethod::KdTree) tree = detail::build_kdtree(points);

  // One seed per restart, drawn up front: restart r is the same whatever the others do.
  std::mt19937_64 master(options.seed);
  std::vector<uint64_t> seeds(static_cast<size_t>(options.restarts));
  for (auto& s : seeds) s = master();

  // Restarts run side by side, one thread each: their loops are too short to share threads
  // well (thread start-up on a busy machine costs more than a seeding step), and each restart
  // gives the same result whichever thread runs it. Lloyd's products have BLAS's own threads,
  // so its restarts stay one after another.
  const unsigned side_by_side =
      method == KMeansMethod::Lloyd ? 1u : std::min<unsigned>(settings.threads, static_cast<unsigned>(options.restarts));
  detail::RunSettings restart_settings = settings;
  restart_settings.threads = std::max(1u, settings.threads / side_by_side);
  restart_settings.labels = false;
  std::mutex callback_mutex;  // the caller's callbacks see one thread at a time
  const std::function<void()> check_cancelled = [&] {
    std::lock_guard<std::mutex> lock(callback_mutex);
    options.check_cancelled();
  };
  if (options.check_cancelled) restart_settings.check_cancelled = &check_cancelled;
  int finished = 0;

  std::vector<std::mt19937_64> generators(seeds.begin(), seeds.end());
  std::vector<detail::Seeds> initial = detail::seed_restarts(points, options.clusters, settings.threads, generators,
                                                             restart_settings.check_cancelled);
  std::vector<detail::RunResult> runs(static_cast<size_t>(options.restarts));
  parallel_blocks(options.restarts, 1, side_by_side, [&](BlockRange block) {
    const size_t r = block.index;
    RowMatrix& centres = initial[r].centres;
    switch (method) {
      case KMeansMethod::Lloyd: runs[r] = detail::run_lloyd(points, point_norms, std::move(centres), restart_settings); break;
      case KMeansMethod::Hamerly:
        runs[r] = detail::run_hamerly(points, point_norms, std::move(centres), initial[r].nearest, restart_settings);
        break;
      default: runs[r] = detail::run_kdtree(points, point_norms, *tree, std::move(centres), restart_settings); break;
    }
    if (options.progress) {
      std::lock_guard<std::mutex> lock(callback_mutex);
      options.progress(static_cast<double>(++finished) / options.restarts);
    }
  });

  KMeansResult best;
  best.method = method;
  for (size_t r = 0; r < runs.size(); ++r) {
    detail::RunResult& run = runs[r];
    best.empty_cluster_repairs += run.repairs;
    if (r == 0 || run.inertia < best.inertia) {
      best.centroids = std::move(run.centroids);
      best.labels = std::move(run.labels);
      best.inertia = run.inertia;
      best.iterations = run.iterations;
      best.converged = run.converged;
      best.best_restart = static_cast<int>(r);
    }
  }
  if (best.labels.size() == 0) {
    Eigen::VectorXd distance_sq;
    detail::assign_all(points, point_norms, best.centroids, settings.threads, best.labels, distance_sq);
  }
  return best;
}

}  // namespace pipeline::cluster
