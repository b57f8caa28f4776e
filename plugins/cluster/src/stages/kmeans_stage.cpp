#include "kmeans_stage.h"

#include "force_frames.h"
#include "kmeans.h"

namespace pipeline::cluster {

void KMeansStage::run(Context& ctx) const {
  const auto in = ctx.get(forces);
  const RowMatrix points = stack_frames(*in);
  KMeansOptions options;
  options.clusters = ctx.param(clusters);
  options.restarts = ctx.param(restarts);
  options.max_iterations = ctx.param(max_iterations);
  options.tolerance = ctx.param(tolerance);
  options.method = parse_kmeans_method(ctx.param(method));
  options.kdtree_max_dimension = ctx.param(kdtree_max_dimension);
  options.threads = ctx.threads();
  options.seed = ctx.rng()();
  options.check_cancelled = [&ctx] { ctx.check_cancelled(); };
  options.progress = [&ctx](double f) { ctx.progress(f, "k-means restarts"); };
  const KMeansResult result = kmeans(points, options);

  ForceClustering out;
  out.method = "kmeans/" + to_string(result.method);
  for (const auto& demo : in->demos) out.demo_ids.push_back(demo.demo_id);
  out.labels = split_labels(*in, result.labels);
  out.centroids = result.centroids;
  out.inertia = result.inertia;
  out.iterations = result.iterations;
  out.converged = result.converged;
  ctx.log().info("k-means ({}): {} frames x {} vertices, N = {}, inertia {:.6g} after {} iterations (restart {})",
                 to_string(result.method), points.rows(), points.cols(), options.clusters, result.inertia,
                 result.iterations, result.best_restart);
  if (!result.converged)
    ctx.log().warn("k-means stopped at the iteration cap ({}) before meeting the tolerance", options.max_iterations);
  if (result.empty_cluster_repairs > 0)
    ctx.log().info("{} empty clusters were refilled with the farthest frames", result.empty_cluster_repairs);
  ctx.set(clustering, std::move(out));
}

}  // namespace pipeline::cluster
