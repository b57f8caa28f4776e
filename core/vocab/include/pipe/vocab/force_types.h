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
  double t_begin = 0, t_end = 0;
};

struct PIPE_VOCAB_API ForceTypes : Value {
  PIPE_VALUE_TYPE("ForceTypes");
  ~ForceTypes() override;
  std::string method;                  // "kmeans", "gmm", ...
  std::vector<std::string> demo_ids;
  Eigen::MatrixXd centroids;           // N x vertices: F_k, the mean force of each type
  int no_force_type = -1;              // the type whose mean force is (nearly) zero
  std::vector<Eigen::VectorXi> labels; // per demonstration, one label per frame
  std::vector<ForceSegment> segments;  // all demonstrations, in time order within each
  double inertia = 0;                  // sum of squared distances to the assigned centroid
};

}  // namespace v0
}  // namespace pipeline
