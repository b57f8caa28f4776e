// Benchmark data: force frames shaped like the glove's projected forces (a few contact patches
// of varying strength on a ~2000-vertex surface, one no-force type, sensor noise), and a
// low-dimensional blob set.
#pragma once

#include "kmeans.h"

#include <cstdint>

namespace pipeline::cluster::bench {

// demos x frames rows, `vertices` columns, drawn from `types` patterns (type 0 is no force).
RowMatrix synthetic_force_frames(int demos, int frames, int vertices, int types, uint64_t seed);

// `points` samples of `clusters` overlapping Gaussian blobs in `dimension` dimensions.
RowMatrix synthetic_blobs(int points, int dimension, int clusters, uint64_t seed);

}  // namespace pipeline::cluster::bench
