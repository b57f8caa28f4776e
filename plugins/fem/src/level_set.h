// A rigid obstacle (a gripper finger, a plate) as an OpenVDB narrow-band signed distance field
// (Museth et al. 2013) built from its closed triangle mesh by openvdb::tools::meshToLevelSet, as
// the mirroring paper does for the robot gripper. Distances are negative inside.
#pragma once

#include <Eigen/Core>

#include <memory>

namespace pipeline::fem {

class LevelSet {
 public:
  // `voxel_size` (m) sets the resolution; the field is exact to about a voxel within
  // `half_band` (m) of the surface and reads +half_band / -half_band beyond it.
  LevelSet(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces, double voxel_size, double half_band);
  ~LevelSet();
  LevelSet(LevelSet&&) noexcept;
  LevelSet& operator=(LevelSet&&) noexcept;

  // Trilinear interpolation of the field at p (mesh frame), and its exact gradient, so that
  // the contact energy and forces built on it are consistent.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;
  double half_band() const { return half_band_; }
  double voxel_size() const { return voxel_size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double voxel_size_ = 0, half_band_ = 0;
};

}  // namespace pipeline::fem
