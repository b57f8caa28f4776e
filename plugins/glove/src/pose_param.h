// A pose given as a stage parameter, x y z (m) qx qy qz qw, as a transform.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace pipeline::glove {

// Throws pipeline::Error naming the parameter for a wrong count or a quaternion that is not unit.
Eigen::Isometry3d pose_param(const std::vector<double>& t, const char* name);

}  // namespace pipeline::glove
