// Silhouette coefficient (Rousseeuw 1987) of a labelling, on a sample of the points: for each
// sampled point, a = mean distance to its own cluster, b = smallest mean distance to another
// cluster, s = (b - a) / max(a, b); the score is the mean s. Near 1: tight, well separated.
#pragma once

#include "kmeans.h"

#include <vector>

namespace pipeline::cluster {

// Pairwise Euclidean distances of the sampled rows, computed once and reused for every k.
class SilhouetteSample {
 public:
  SilhouetteSample(const RowMatrix& points, std::vector<std::ptrdiff_t> rows);
  // The silhouette of `labels` (one per point of the full set), over the sampled rows only.
  double score(const Eigen::VectorXi& labels, int clusters) const;
  const std::vector<std::ptrdiff_t>& rows() const { return rows_; }

 private:
  std::vector<std::ptrdiff_t> rows_;
  Eigen::MatrixXd distances_;
};

}  // namespace pipeline::cluster
