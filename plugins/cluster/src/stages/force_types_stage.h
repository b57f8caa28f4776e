// cluster.force_types: segments and mean forces from a clustering (mirroring paper, eq. 3).
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/forces.h>

namespace pipeline::cluster {

struct ForceTypesStage : Stage {
  ForceTypesStage()
      : Stage("cluster.force_types",
              "Turns per-frame force clusters into force types (mirroring paper, eq. 3): consecutive frames of a "
              "demonstration with the same label form a segment, every segment and every type gets its mean force "
              "F_k, and the type of (nearly) zero mean force is identified as 'no force'. Accepts the output of any "
              "clustering stage (cluster.kmeans, cluster.minibatch_kmeans).") {}
  Input<VertexForces> forces = input<VertexForces>("forces", "The per-vertex force magnitudes that were clustered.");
  Input<ForceClustering> clustering = input<ForceClustering>("clustering", "Cluster of every frame.");
  Output<ForceTypes> force_types = output<ForceTypes>("force_types", "Labels, segments, F_k, the no-force type.");
  Param<int> min_segment_frames =
      param("min_segment_frames", 1, "Runs shorter than this many frames join the preceding segment; 1 keeps every "
                                     "run as its own segment.")
          .range(1, 10000);
  Param<double> no_force_threshold =
      param("no_force_threshold", 0.1, "Largest mean magnitude per vertex of the type called 'no force'.")
          .min(0)
          .unit("N");

  void run(Context& ctx) const override;
};

}  // namespace pipeline::cluster
