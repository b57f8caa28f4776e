// Squared Euclidean distance between two rows: the innermost loop of seeding, bound tightening
// and the kd-tree leaves. The library is built for baseline x86-64 (two-wide SSE2); long rows
// (per-vertex force frames) go through a four-wide fused multiply-add version on processors
// that have AVX2 and FMA, picked once at run time. Short rows stay inline, where a call would
// cost more than the arithmetic.
#pragma once

#include <cstddef>

namespace pipeline::cluster {

// Rows of at least this many coordinates use the out-of-line, vectorised kernel.
constexpr std::ptrdiff_t kWideRow = 16;

double squared_distance_wide(const double* a, const double* b, std::ptrdiff_t dimension);

inline double squared_distance(const double* a, const double* b, std::ptrdiff_t dimension) {
  if (dimension >= kWideRow) return squared_distance_wide(a, b, dimension);
  double sum = 0;
  for (std::ptrdiff_t j = 0; j < dimension; ++j) {
    const double e = a[j] - b[j];
    sum += e * e;
  }
  return sum;
}

}  // namespace pipeline::cluster
