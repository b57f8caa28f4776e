// The rigid motion that carries a set of markers from a reference configuration to where they
// are now: how a body is tracked from its markers alone (a Nexus Trajectories section), as
// Tracker does for its objects.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>

namespace pipeline::mocap {

// (R, t) minimising sum |R reference_i + t - current_i|^2 over the columns given (least squares
// by the SVD of the cross-covariance, Arun, Huang and Blostein 1987, with the reflection
// excluded). None when fewer than three markers are given or they are nearly collinear: the
// second singular value of their centred reference positions below `min_spread` (metres).
std::optional<Eigen::Isometry3d> fit_rigid_motion(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& current,
                                                  double min_spread);

}  // namespace pipeline::mocap
