// Lloyd's iteration: assign every point (one matrix product), then move every centroid to the
// mean of its points.
#include "kmeans_detail.h"

namespace pipeline::cluster::detail {

RunResult run_lloyd(const RowMatrix& points, const Eigen::VectorXd& point_norms, RowMatrix centroids,
                    const RunSettings& settings) {
  RunResult run;
  const int k = static_cast<int>(centroids.rows());
  Eigen::VectorXi labels, previous;
  Eigen::VectorXd distance_sq, counts;
  RowMatrix sums;
  for (run.iterations = 1; run.iterations <= settings.max_iterations; ++run.iterations) {
    if (settings.check_cancelled && *settings.check_cancelled) (*settings.check_cancelled)();
    assign_all(points, point_norms, centroids, settings.threads, labels, distance_sq);
    if (run.iterations > 1 && labels == previous) {
      run.converged = true;
      break;
    }
    cluster_sums(points, labels, k, settings.threads, sums, counts);
    run.repairs += repair_empty_clusters(points, labels, distance_sq, sums, counts);
    RowMatrix updated = means(sums, counts);
    const double shift = (updated - centroids).squaredNorm();
    centroids = std::move(updated);
    previous = labels;
    if (shift <= settings.shift_tolerance) {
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
