#include "tracks.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

void set_pose(RigidBodyTrack& t, Eigen::Index f, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  t.position.row(f) = p.transpose();
  t.orientation.row(f) << q.w(), q.x(), q.y(), q.z();
}

void check_sizes(const RigidBodyTrack& t, const Eigen::VectorXd& time) {
  if (t.position.rows() != time.size() || t.orientation.rows() != time.size() ||
      t.valid.size() != static_cast<size_t>(time.size()))
    throw Error(fmt::format("rigid body '{}': {} times but {} positions, {} orientations, {} validity flags", t.name,
                            time.size(), t.position.rows(), t.orientation.rows(), t.valid.size()));
}

}  // namespace

Eigen::Quaterniond orientation_at(const RigidBodyTrack& t, Eigen::Index f) {
  return Eigen::Quaterniond(t.orientation(f, 0), t.orientation(f, 1), t.orientation(f, 2), t.orientation(f, 3));
}

size_t fill_gaps(RigidBodyTrack& track, const Eigen::VectorXd& time, double max_gap) {
  check_sizes(track, time);
  const auto n = static_cast<Eigen::Index>(track.valid.size());
  size_t filled = 0;
  Eigen::Index f = 0;
  while (f < n) {
    if (track.valid[static_cast<size_t>(f)]) {
      ++f;
      continue;
    }
    Eigen::Index end = f;
    while (end < n && !track.valid[static_cast<size_t>(end)]) ++end;
    const Eigen::Index before = f - 1, after = end;  // the valid frames around the gap
    if (before >= 0 && after < n && time(after) - time(before) <= max_gap) {
      const Eigen::Quaterniond qa = orientation_at(track, before), qb = orientation_at(track, after);
      const Eigen::Vector3d pa = track.position.row(before).transpose(), pb = track.position.row(after).transpose();
      for (Eigen::Index k = f; k < end; ++k) {
        const double s = (time(k) - time(before)) / (time(after) - time(before));
        set_pose(track, k, pa + s * (pb - pa), qa.slerp(s, qb).normalized());
        track.valid[static_cast<size_t>(k)] = true;
        ++filled;
      }
    }
    f = end;
  }
  return filled;
}

RigidBodyTrack resample(const RigidBodyTrack& track, const Eigen::VectorXd& track_time, const Eigen::VectorXd& times) {
  check_sizes(track, track_time);
  RigidBodyTrack out;
  out.name = track.name;
  out.position = Eigen::MatrixX3d::Zero(times.size(), 3);
  out.orientation.resize(times.size(), 4);
  out.valid.assign(static_cast<size_t>(times.size()), false);
  const Eigen::Index n = track_time.size();
  for (Eigen::Index i = 0; i < times.size(); ++i) {
    out.orientation.row(i) << 1, 0, 0, 0;
    const double t = times(i);
    if (n == 0 || t < track_time(0) || t > track_time(n - 1)) continue;
    const double* it = std::upper_bound(track_time.data(), track_time.data() + n, t);
    Eigen::Index b = std::min<Eigen::Index>(it - track_time.data(), n - 1);
    Eigen::Index a = std::max<Eigen::Index>(b - 1, 0);
    if (track_time(a) == t) b = a;
    if (!track.valid[static_cast<size_t>(a)] || !track.valid[static_cast<size_t>(b)]) continue;
    const double s = b == a ? 0.0 : (t - track_time(a)) / (track_time(b) - track_time(a));
    set_pose(out, i, (1 - s) * track.position.row(a).transpose() + s * track.position.row(b).transpose(),
             orientation_at(track, a).slerp(s, orientation_at(track, b)).normalized());
    out.valid[static_cast<size_t>(i)] = true;
  }
  return out;
}

Eigen::VectorXd unwrap(const Eigen::VectorXd& a) {
  Eigen::VectorXd out = a;
  double offset = 0;
  for (Eigen::Index i = 1; i < a.size(); ++i) {
    const double step = a(i) - a(i - 1);
    offset -= 2 * kPi * std::round(step / (2 * kPi));
    out(i) = a(i) + offset;
  }
  return out;
}

LidState lid_state(const MocapRecording& rec, const std::string& bottle_name, const std::string& lid_name) {
  const RigidBodyTrack& bottle = rec.body(bottle_name);
  const RigidBodyTrack& lid = rec.body(lid_name);
  check_sizes(bottle, rec.time);
  check_sizes(lid, rec.time);
  const Eigen::Index n = rec.time.size();
  LidState s;
  s.distance = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd twist = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Index> good;
  for (Eigen::Index f = 0; f < n; ++f) {
    if (!bottle.valid[static_cast<size_t>(f)] || !lid.valid[static_cast<size_t>(f)]) continue;
    const Eigen::Quaterniond qb = orientation_at(bottle, f), ql = orientation_at(lid, f);
    const Eigen::Vector3d rel_p = qb.conjugate() * (lid.position.row(f) - bottle.position.row(f)).transpose();
    const Eigen::Quaterniond rel = qb.conjugate() * ql;
    s.distance(f) = rel_p.norm();
    // Swing-twist: the rotation about the bottle's axis is 2 atan2(z, w) of the relative quaternion.
    twist(f) = 2 * std::atan2(rel.z(), rel.w());
    good.push_back(f);
  }
  if (good.empty())
    throw Error(fmt::format("mocap recording '{}': '{}' and '{}' are never both tracked", rec.id, bottle_name, lid_name));
  s.invalid = static_cast<size_t>(n) - good.size();
  // Unwrap over the valid frames only, then measure from the first.
  Eigen::VectorXd valid_twist(static_cast<Eigen::Index>(good.size()));
  for (size_t i = 0; i < good.size(); ++i) valid_twist(static_cast<Eigen::Index>(i)) = twist(good[i]);
  valid_twist = unwrap(valid_twist);
  valid_twist.array() -= valid_twist(0);
  s.angle = Eigen::VectorXd::Zero(n);
  for (size_t i = 0; i < good.size(); ++i) s.angle(good[i]) = valid_twist(static_cast<Eigen::Index>(i));
  // Interpolate the frames where either body was lost.
  for (Eigen::Index f = 0, k = 0; f < n; ++f) {
    while (k + 1 < static_cast<Eigen::Index>(good.size()) && good[static_cast<size_t>(k + 1)] <= f) ++k;
    const Eigen::Index a = good[static_cast<size_t>(k)];
    if (a == f) continue;
    if (f < a || k + 1 >= static_cast<Eigen::Index>(good.size())) {
      s.distance(f) = s.distance(a);
      s.angle(f) = s.angle(a);
      continue;
    }
    const Eigen::Index b = good[static_cast<size_t>(k + 1)];
    const double w = (rec.time(f) - rec.time(a)) / (rec.time(b) - rec.time(a));
    s.distance(f) = (1 - w) * s.distance(a) + w * s.distance(b);
    s.angle(f) = (1 - w) * s.angle(a) + w * s.angle(b);
  }
  return s;
}

Eigen::VectorXd segment_means(const Eigen::VectorXd& values, const Eigen::VectorXi& first, const Eigen::VectorXi& last) {
  Eigen::VectorXd out(first.size());
  for (Eigen::Index i = 0; i < first.size(); ++i) {
    if (first(i) < 0 || last(i) < first(i) || last(i) >= values.size())
      throw Error(fmt::format("segment {} covers frames {}..{}, the series has {}", i, first(i), last(i), values.size()));
    out(i) = values.segment(first(i), last(i) - first(i) + 1).mean();
  }
  return out;
}

Eigen::VectorXd segment_mid_times(const Eigen::VectorXd& time, const Eigen::VectorXi& first, const Eigen::VectorXi& last) {
  const Eigen::VectorXd begin = segment_means(time, first, first), end = segment_means(time, last, last);
  return 0.5 * (begin + end);
}

void normalise(ObjectStates& states) {
  double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin, amin = dmin, amax = -dmin;
  for (const ObjectStateSeries& s : states.demos) {
    if (s.distance.size() == 0) continue;
    dmin = std::min(dmin, s.distance.minCoeff());
    dmax = std::max(dmax, s.distance.maxCoeff());
    amin = std::min(amin, s.angle.minCoeff());
    amax = std::max(amax, s.angle.maxCoeff());
  }
  if (!std::isfinite(dmin)) throw Error("object state: nothing to normalise");
  auto scale = [](Eigen::VectorXd& v, double lo, double hi) {
    if (hi > lo) v = ((v.array() - lo) / (hi - lo)).matrix();
    else v.setZero();
  };
  for (ObjectStateSeries& s : states.demos) {
    scale(s.distance, dmin, dmax);
    scale(s.angle, amin, amax);
  }
  states.normalised = true;
  states.distance_min = dmin;
  states.distance_max = dmax;
  states.angle_min = amin;
  states.angle_max = amax;
}

}  // namespace pipeline::mocap
