#include "synthetic_forces.h"

#include <algorithm>
#include <random>

namespace pipeline::cluster::bench {

RowMatrix synthetic_force_frames(int demos, int frames, int vertices, int types, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> vertex(0, vertices - 1), patch_count(1, 3), length(20, 80);
  std::uniform_real_distribution<double> amplitude(0.5, 5.0), width(20.0, 120.0);
  std::normal_distribution<double> noise(0.0, 0.15), gain(1.0, 0.15);
  RowMatrix patterns = RowMatrix::Zero(types, vertices);
  for (int t = 1; t < types; ++t)
    for (int p = patch_count(rng); p > 0; --p) {
      const int centre = vertex(rng);
      const double a = amplitude(rng), w = width(rng);
      for (int v = 0; v < vertices; ++v) patterns(t, v) += a * std::exp(-0.5 * std::pow((v - centre) / w, 2));
    }
  RowMatrix frames_out(static_cast<Eigen::Index>(demos) * frames, vertices);
  std::uniform_int_distribution<int> type(0, types - 1);
  Eigen::Index row = 0;
  for (int d = 0; d < demos; ++d) {
    int remaining = 0, current = 0;
    for (int f = 0; f < frames; ++f, ++row) {
      if (remaining-- <= 0) current = type(rng), remaining = length(rng);
      const double g = gain(rng);
      for (int v = 0; v < vertices; ++v) frames_out(row, v) = std::max(0.0, g * patterns(current, v) + noise(rng));
    }
  }
  return frames_out;
}

RowMatrix synthetic_blobs(int points, int dimension, int clusters, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> where(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.6);
  RowMatrix centres(clusters, dimension);
  for (int c = 0; c < clusters; ++c)
    for (int j = 0; j < dimension; ++j) centres(c, j) = where(rng);
  std::uniform_int_distribution<int> which(0, clusters - 1);
  RowMatrix out(points, dimension);
  for (int i = 0; i < points; ++i) {
    const int c = which(rng);
    for (int j = 0; j < dimension; ++j) out(i, j) = centres(c, j) + noise(rng);
  }
  return out;
}

}  // namespace pipeline::cluster::bench
