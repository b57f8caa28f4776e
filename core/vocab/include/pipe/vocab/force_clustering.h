// A clustering of force frames: what a clustering stage (K-means, mini-batch K-means, ...)
// hands to the force categorisation (mirroring paper, eq. 2). Any clustering stage that makes
// this type can replace another.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// Stored as a directory: index.json, centroids.npy and labels_<demo>.npy.
struct PIPE_VOCAB_API ForceClustering : Value {
  PIPE_VALUE_TYPE("ForceClustering");
  ~ForceClustering() override;
  std::string method;                   // e.g. "kmeans/hamerly", "kmeans/kdtree", "minibatch_kmeans"
  std::vector<std::string> demo_ids;    // in the order of the VertexForces it clustered
  std::vector<Eigen::VectorXi> labels;  // per demonstration, the cluster of every frame
  Eigen::MatrixXd centroids;            // N x vertices, newtons
  double inertia = 0;                   // sum of squared distances to the assigned centroid, N^2
  int iterations = 0;                   // of the kept run
  bool converged = false;               // the kept run met the tolerance before the cap
};

}  // namespace v0
}  // namespace pipeline
