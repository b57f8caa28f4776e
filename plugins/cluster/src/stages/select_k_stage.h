// cluster.select_k: inertia and silhouette against the number of force types.
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/types.h>
#include <pipe/vocab/forces.h>

namespace pipeline::cluster {

struct SelectKStage : Stage {
  SelectKStage()
      : Stage("cluster.select_k",
              "Model selection for the number of force types: fits K-means for every N in [k_min, k_max] and "
              "reports its inertia and its silhouette coefficient (on a fixed random sample of frames) as a table, "
              "plotted to select_k_inertia.svg and select_k_silhouette.svg in the artifact directory. An elbow in "
              "the inertia or a peak of the silhouette suggests N.") {}
  Input<VertexForces> forces = input<VertexForces>("forces", "Per-vertex force magnitudes of every demonstration.");
  Output<Table> scores = output<Table>("scores", "Columns clusters, inertia (N^2), silhouette ([-1, 1]).");
  Param<int> k_min = param("k_min", 2, "Smallest N tried.").range(2, 1000);
  Param<int> k_max = param("k_max", 30, "Largest N tried.").range(2, 1000);
  Param<int> restarts = param("restarts", 3, "K-means restarts per N.").range(1, 1000);
  Param<int> silhouette_sample =
      param("silhouette_sample", 2000, "Frames the silhouette is computed on (its cost grows with the square).")
          .range(2, 20000);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::cluster
