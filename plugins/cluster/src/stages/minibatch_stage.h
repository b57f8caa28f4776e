// cluster.minibatch_kmeans: the swappable, approximate clustering stage.
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/forces.h>

namespace pipeline::cluster {

struct MiniBatchStage : Stage {
  MiniBatchStage()
      : Stage("cluster.minibatch_kmeans",
              "Clusters force frames into N types with mini-batch K-means (Sculley 2010): k-means++ seedings on a "
              "sample, then per-centroid running means over random batches. Much cheaper than exact K-means on "
              "many frames, at a somewhat higher inertia; produces the same ForceClustering, so it replaces "
              "cluster.kmeans with one line of the pipeline.") {}
  Input<VertexForces> forces = input<VertexForces>("forces", "Per-vertex force magnitudes of every demonstration.");
  Output<ForceClustering> clustering = output<ForceClustering>("clustering", "Type of every frame, type centroids.");
  Param<int> clusters = param("clusters", 21, "Number of force types N.").range(1, 1000);
  Param<int> batch_size = param("batch_size", 1024, "Frames per batch.").range(1, 1000000);
  Param<int> max_steps = param("max_steps", 500, "Batch cap.").range(1, 1000000);
  Param<int> restarts = param("restarts", 3, "Seedings compared on a validation sample.").range(1, 1000);
  Param<int> patience =
      param("patience", 20, "Stop after this many batches without a lower smoothed batch inertia.").range(1, 100000);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::cluster
