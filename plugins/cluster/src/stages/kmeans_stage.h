// cluster.kmeans: categorises force frames into N types with K-means (mirroring paper, eq. 2).
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/forces.h>

namespace pipeline::cluster {

struct KMeansStage : Stage {
  KMeansStage()
      : Stage("cluster.kmeans",
              "Clusters every frame of projected hand forces (one coordinate per mesh vertex) into N force types "
              "with K-means (mirroring paper, eq. 2; Kanungo et al. 2002): greedy k-means++ seeding, several "
              "restarts keeping the lowest inertia, Lloyd iterations accelerated by Hamerly's bounds for "
              "high-dimensional frames or by kd-tree filtering for low-dimensional ones. Deterministic for the "
              "graph seed, whatever the thread count.") {}
  Input<VertexForces> forces = input<VertexForces>("forces", "Per-vertex force magnitudes of every demonstration.");
  Output<ForceClustering> clustering = output<ForceClustering>("clustering", "Type of every frame, type centroids.");
  Param<int> clusters = param("clusters", 21, "Number of force types N (the paper uses 21).").range(1, 1000);
  Param<int> restarts = param("restarts", 10, "Independent k-means++ seedings; the lowest inertia wins.").range(1, 1000);
  Param<int> max_iterations = param("max_iterations", 300, "Iteration cap per restart.").range(1, 100000);
  Param<double> tolerance =
      param("tolerance", 1e-4, "Stop when the summed squared centroid shift is below this times the data's mean "
                               "per-vertex variance (scikit-learn's convention).")
          .range(0, 1);
  Param<std::string> method =
      param("method", "auto", "Iteration scheme: auto (kdtree up to kdtree_max_dimension, else hamerly), lloyd, "
                              "hamerly, kdtree. All reach the same fixed point from the same seeds.")
          .choices({"auto", "lloyd", "hamerly", "kdtree"});
  Param<int> kdtree_max_dimension =
      param("kdtree_max_dimension", 8, "Largest dimension for which auto picks kd-tree filtering.").range(1, 64);

  void run(Context& ctx) const override;
};

}  // namespace pipeline::cluster
