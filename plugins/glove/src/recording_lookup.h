// Finding one demonstration's frames in the glove stages' per-recording series: the series of
// a recording by id, the frame where an aligned demonstration starts, a body's pose at a frame.
#pragma once

#include <pipe/error.h>
#include <pipe/vocab/mocap.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <string>
#include <vector>

namespace pipeline::glove {

Eigen::Isometry3d pose_at(const RigidBodyTrack& track, Eigen::Index frame);

// The first frame of `series_time` equal to `t0`: recordings cut by mocap.align are a contiguous
// part of the stream the glove stages saw.
Eigen::Index offset_of(const Eigen::VectorXd& series_time, double t0, const std::string& what, const std::string& id);

template <class Series>
const Series& find_series(const std::vector<Series>& all, const std::string& id, const char* port) {
  for (const Series& s : all)
    if (s.id == id) return s;
  throw Error(fmt::format("input '{}' has no recording '{}'", port, id));
}

}  // namespace pipeline::glove
