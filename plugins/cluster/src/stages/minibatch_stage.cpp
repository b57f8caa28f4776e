#include "minibatch_stage.h"

#include "force_frames.h"
#include "minibatch_kmeans.h"

namespace pipeline::cluster {

void MiniBatchStage::run(Context& ctx) const {
  const auto in = ctx.get(forces);
  const RowMatrix points = stack_frames(*in);
  MiniBatchOptions options;
  options.clusters = ctx.param(clusters);
  options.batch_size = ctx.param(batch_size);
  options.max_steps = ctx.param(max_steps);
  options.restarts = ctx.param(restarts);
  options.patience = ctx.param(patience);
  options.threads = ctx.threads();
  options.seed = ctx.rng()();
  options.check_cancelled = [&ctx] { ctx.check_cancelled(); };
  const MiniBatchResult result = minibatch_kmeans(points, options);
  ForceClustering out;
  out.method = "minibatch_kmeans";
  for (const auto& demo : in->demos) out.demo_ids.push_back(demo.demo_id);
  out.labels = split_labels(*in, result.labels);
  out.centroids = result.centroids;
  out.inertia = result.inertia;
  out.iterations = result.steps;
  out.converged = result.converged;
  ctx.log().info("mini-batch k-means: N = {}, inertia {:.6g} after {} batches", options.clusters, result.inertia,
                 result.steps);
  if (!result.converged) ctx.log().warn("mini-batch k-means stopped at the batch cap ({})", options.max_steps);
  ctx.set(clustering, std::move(out));
}

}  // namespace pipeline::cluster
