#include "recording_lookup.h"

#include <algorithm>
#include <cmath>

namespace pipeline::glove {

Eigen::Isometry3d pose_at(const RigidBodyTrack& t, Eigen::Index f) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(t.position.row(f).transpose());
  p.rotate(Eigen::Quaterniond(t.orientation(f, 0), t.orientation(f, 1), t.orientation(f, 2), t.orientation(f, 3)).normalized());
  return p;
}

Eigen::Index offset_of(const Eigen::VectorXd& series_time, double t0, const std::string& what, const std::string& id) {
  const double* it = std::lower_bound(series_time.data(), series_time.data() + series_time.size(), t0 - 1e-9);
  const Eigen::Index i = it - series_time.data();
  if (i >= series_time.size() || std::abs(series_time(i) - t0) > 1e-9)
    throw Error(fmt::format("recording '{}': the {} have no frame at t = {} s (were they computed from the same glove "
                            "stream?)",
                            id, what, t0));
  return i;
}

}  // namespace pipeline::glove
