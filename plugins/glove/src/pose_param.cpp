#include "pose_param.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>

namespace pipeline::glove {

Eigen::Isometry3d pose_param(const std::vector<double>& t, const char* name) {
  if (t.size() != 7) throw Error(fmt::format("{}: 7 values (x y z qx qy qz qw), got {}", name, t.size()));
  const Eigen::Quaterniond q(t[6], t[3], t[4], t[5]);
  if (std::abs(q.norm() - 1) > 1e-3)
    throw Error(fmt::format("{}: the quaternion ({}, {}, {}, {}) is not a unit quaternion", name, t[3], t[4], t[5], t[6]));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(t[0], t[1], t[2]));
  pose.rotate(q.normalized());
  return pose;
}

}  // namespace pipeline::glove
