// Force categorisation (mirroring paper, eq. 2-3): from per-frame cluster labels to segments of
// equal force type, the mean force of every segment and of every type (F_k), and the type that
// means "no force".
#pragma once

#include <pipe/vocab/force_clustering.h>
#include <pipe/vocab/force_types.h>
#include <pipe/vocab/forces.h>

#include <string>
#include <vector>

namespace pipeline::cluster {

struct CategorizationOptions {
  // Runs of fewer frames are absorbed by the preceding segment (the following one at the start
  // of a demonstration): label flicker at type boundaries is not a force of its own. 1 keeps all.
  int min_segment_frames = 1;
  // The type of smallest mean force is "no force" when its mean magnitude over the vertices is at
  // most this (newtons); otherwise no type is.
  double no_force_threshold = 0.1;
};

struct Categorization {
  ForceTypes types;
  std::vector<std::string> warnings;  // for the run record
};

// Throws pipeline::Error when the clustering does not match the forces (demonstrations, frames,
// vertices) or a label is out of range.
Categorization categorize_forces(const VertexForces& forces, const ForceClustering& clustering,
                                 const CategorizationOptions& options);

}  // namespace pipeline::cluster
