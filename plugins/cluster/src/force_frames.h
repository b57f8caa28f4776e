// Per-frame force vectors of all demonstrations as one point set (mirroring paper, eq. 2:
// each frame's projected force F_t^o is one point, one coordinate per mesh vertex).
#pragma once

#include "kmeans.h"

#include <pipe/vocab/forces.h>

#include <vector>

namespace pipeline::cluster {

// Rows are the frames of demos[0], then demos[1], ... Throws pipeline::Error naming the
// demonstration, frame and vertex of a NaN or infinite magnitude, a demonstration whose vertex
// count or time vector disagrees, no frames at all, or force data that is zero everywhere.
RowMatrix stack_frames(const VertexForces& forces);

// Splits one label per stacked row back into one vector per demonstration.
std::vector<Eigen::VectorXi> split_labels(const VertexForces& forces, const Eigen::VectorXi& labels);

}  // namespace pipeline::cluster
