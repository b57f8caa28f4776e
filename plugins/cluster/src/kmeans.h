// K-means clustering (Lloyd's problem: minimise the sum of squared distances to the nearest of
// k centroids) with k-means++ seeding, restarts, and three exact iteration schemes that reach
// the same fixed points at different cost:
//
//   Lloyd    every point against every centroid each iteration, as one matrix product (BLAS).
//   Hamerly  one upper and one lower bound per point skip most distance computations once the
//            centroids settle (Hamerly 2010); the choice for high-dimensional data such as
//            per-vertex force frames.
//   KdTree   the filtering algorithm of Kanungo et al. 2002 (the one the mirroring paper cites):
//            a kd-tree over the points, whole cells are assigned to a centroid at once; wins in
//            low dimension.
//
//   KMeansOptions options;
//   options.clusters = 21;
//   KMeansResult result = kmeans(points, options);   // points: one row per sample
#pragma once

#include <Eigen/Core>

#include <pipe/row_matrix.h>

#include <cstdint>
#include <functional>
#include <string>

namespace pipeline::cluster {

using pipeline::RowMatrix;  // frames as rows, the vocabulary's order for frames x vertices

enum class KMeansMethod { Automatic, Lloyd, Hamerly, KdTree };

KMeansMethod parse_kmeans_method(const std::string& name);
std::string to_string(KMeansMethod method);

struct KMeansOptions {
  int clusters = 21;
  int restarts = 10;          // independent seedings; the run with the lowest inertia is kept
  int max_iterations = 300;   // per restart
  // Convergence: the summed squared centroid shift of one iteration falls below
  // tolerance * (mean per-feature variance of the data), as in scikit-learn, or no point
  // changes cluster.
  double tolerance = 1e-4;
  KMeansMethod method = KMeansMethod::Automatic;
  int kdtree_max_dimension = 8;  // Automatic picks KdTree up to this dimension, Hamerly above
  unsigned threads = 1;
  uint64_t seed = 0;
  // Called between iterations; may throw to abandon the fit (cancellation).
  std::function<void()> check_cancelled;
  // Fraction of the restarts done, in [0, 1].
  std::function<void(double)> progress;
};

struct KMeansResult {
  RowMatrix centroids;        // clusters x dimension
  Eigen::VectorXi labels;     // nearest centroid of every point
  double inertia = 0;         // sum of squared distances of points to their centroid
  int iterations = 0;         // of the kept restart
  bool converged = false;     // the kept restart met the tolerance before the cap
  int best_restart = 0;
  int empty_cluster_repairs = 0;  // over all restarts
  KMeansMethod method = KMeansMethod::Lloyd;  // the scheme actually used
};

// Throws pipeline::Error when the data has NaN or infinite entries, fewer rows than clusters, or
// fewer distinct rows than clusters.
KMeansResult kmeans(const RowMatrix& points, const KMeansOptions& options);

// Sum of squared distances of each point to its labelled centroid.
double inertia(const RowMatrix& points, const RowMatrix& centroids, const Eigen::VectorXi& labels, unsigned threads);

}  // namespace pipeline::cluster
