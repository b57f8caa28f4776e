// IPC's smoothed Coulomb friction profile (Li et al. 2020, eq. 14-15): f0 is the potential's
// profile of the slip y, C1, linear (sliding) above the slip threshold eps and a stiff spring
// below it (static friction); f1 = f0'. Shared by the pads' lagged friction and the lid's thread.
#pragma once

namespace pipeline::fem {

inline double smoothed_friction_f0(double y, double eps) {
  return y >= eps ? y : -y * y * y / (3 * eps * eps) + y * y / eps + eps / 3;
}
inline double smoothed_friction_f1_over_y(double y, double eps) {
  return y >= eps ? 1 / y : -1 / (eps * eps) * y + 2 / eps;
}

}  // namespace pipeline::fem
