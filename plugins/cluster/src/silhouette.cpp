#include "silhouette.h"

#include "kmeans_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::cluster {

SilhouetteSample::SilhouetteSample(const RowMatrix& points, std::vector<std::ptrdiff_t> rows) : rows_(std::move(rows)) {
  const Eigen::Index m = static_cast<Eigen::Index>(rows_.size());
  RowMatrix sample(m, points.cols());
  for (Eigen::Index i = 0; i < m; ++i) sample.row(i) = points.row(rows_[static_cast<size_t>(i)]);
  const Eigen::VectorXd norms = sample.rowwise().squaredNorm();
  RowMatrix d2;
  detail::squared_distances(sample, norms, 0, m, sample, norms, d2);
  distances_ = d2.cwiseSqrt();
  distances_.diagonal().setZero();
}

double SilhouetteSample::score(const Eigen::VectorXi& labels, int clusters) const {
  const Eigen::Index m = static_cast<Eigen::Index>(rows_.size());
  if (m < 2 || clusters < 2) return 0;
  Eigen::VectorXi sample_labels(m);
  Eigen::VectorXd sizes = Eigen::VectorXd::Zero(clusters);
  for (Eigen::Index i = 0; i < m; ++i) sizes[sample_labels[i] = labels[rows_[static_cast<size_t>(i)]]] += 1;
  double total = 0;
  Eigen::VectorXd sums(clusters);
  for (Eigen::Index i = 0; i < m; ++i) {
    sums.setZero();
    for (Eigen::Index j = 0; j < m; ++j) sums[sample_labels[j]] += distances_(i, j);
    const int own = sample_labels[i];
    if (sizes[own] <= 1) continue;  // s = 0 for a singleton, by definition
    const double a = sums[own] / (sizes[own] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int c = 0; c < clusters; ++c)
      if (c != own && sizes[c] > 0) b = std::min(b, sums[c] / sizes[c]);
    if (!std::isfinite(b)) continue;
    const double denominator = std::max(a, b);
    if (denominator > 0) total += (b - a) / denominator;
  }
  return total / static_cast<double>(m);
}

}  // namespace pipeline::cluster
