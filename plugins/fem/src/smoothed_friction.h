// IPC's smoothed Coulomb friction profile (Li et al. 2020, eq. 14-15): f0 is the potential's
// profile of the slip y, C1, linear (sliding) above the slip threshold eps and a stiff spring
// below it (static friction); f1 = f0'. Shared by the pads' lagged friction and the lid's thread.
#pragma once

#include <Eigen/Core>

namespace pipeline::fem {

inline double smoothed_friction_f0(double y, double eps) {
  return y >= eps ? y : -y * y * y / (3 * eps * eps) + y * y / eps + eps / 3;
}
inline double smoothed_friction_f1_over_y(double y, double eps) {
  return y >= eps ? 1 / y : -1 / (eps * eps) * y + 2 / eps;
}

// The Hessian of f0(|u|) in the 2-D slip u, in IPC's positive semi-definite form: sticking,
// (2/eps - y/eps^2) I - u u^T / (eps^2 y); sliding, (I - u u^T / y^2) / y.
inline Eigen::Matrix2d smoothed_friction_hessian(const Eigen::Vector2d& u, double eps) {
  const double y = u.norm();
  if (y >= eps) return (Eigen::Matrix2d::Identity() - u * u.transpose() / (y * y)) / y;
  Eigen::Matrix2d H = (2 / eps - y / (eps * eps)) * Eigen::Matrix2d::Identity();
  if (y > 0) H -= u * u.transpose() / (eps * eps * y);
  return H;
}

}  // namespace pipeline::fem
