// Force types (mirroring paper, eq. 2-3): every frame labelled with one of N clusters of
// projected forces, consecutive equal labels merged into segments, the mean force per type.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct ForceSegment {
  int demo = 0;         // index into ForceTypes::demo_ids
  int first_frame = 0;  // inclusive
  int last_frame = 0;   // inclusive
  int type = 0;         // force type label
  double t_begin = 0, t_end = 0;  // seconds, times of the first and last frame
};

// Stored as a directory: index.json (everything but the matrices), centroids.npy,
// segment_means.npy and labels_<demo>.npy (one label per frame, as float64).
struct PIPE_VOCAB_API ForceTypes : Value {
  PIPE_VALUE_TYPE("ForceTypes");
  ~ForceTypes() override;
  std::string method;                  // "kmeans/hamerly", "minibatch_kmeans", ...
  std::vector<std::string> demo_ids;
  Eigen::MatrixXd centroids;           // N x vertices: F_k, the mean force of each type (eq. 3)
  int no_force_type = -1;              // the type whose mean force is (nearly) zero; -1 if none
  std::vector<Eigen::VectorXi> labels; // per demonstration, the clustering's label of every frame
  std::vector<ForceSegment> segments;  // all demonstrations, in time order within each; a segment
                                       // may have absorbed runs shorter than a minimum length
  Eigen::MatrixXd segment_means;       // segments x vertices: the mean force of each segment
  std::vector<int> type_frames;        // per type, how many frames carry it
  double inertia = 0;                  // sum of squared distances to the assigned centroid
};

}  // namespace v0
}  // namespace pipeline
