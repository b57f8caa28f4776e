// Mini-batch K-means (D. Sculley, "Web-scale k-means clustering", WWW 2010): centroids follow
// per-centroid running means over small random batches, which costs a fraction of a full Lloyd
// step per update. A swappable alternative to exact K-means with the same output.
#pragma once

#include "kmeans.h"

namespace pipeline::cluster {

struct MiniBatchOptions {
  int clusters = 21;
  int batch_size = 1024;
  int max_steps = 500;            // batches, the iteration cap
  int restarts = 3;               // k-means++ seedings compared on a validation sample
  // Stop after this many batches without improvement of the smoothed batch inertia.
  int patience = 20;
  unsigned threads = 1;
  uint64_t seed = 0;
  std::function<void()> check_cancelled;
};

struct MiniBatchResult {
  RowMatrix centroids;
  Eigen::VectorXi labels;  // nearest centroid of every point after the last batch
  double inertia = 0;
  int steps = 0;
  bool converged = false;  // stopped by patience rather than the cap
};

MiniBatchResult minibatch_kmeans(const RowMatrix& points, const MiniBatchOptions& options);

}  // namespace pipeline::cluster
