#include "wrist_trajectory.h"

#include "tracks.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace pipeline::mocap {
namespace {

// Mean flexion of the index and middle fingers (joints 3..6 and 7..10: beta, theta1..3).
double finger_flexion(const HandPoseSeries& hand, Eigen::Index frame) {
  const auto& q = hand.joint_angles;
  return 0.5 * (q(frame, 4) + q(frame, 5) + q(frame, 6) + q(frame, 8) + q(frame, 9) + q(frame, 10));
}

Eigen::Index nearest_frame(const Eigen::VectorXd& time, double t) {
  const double* begin = time.data();
  const double* end = begin + time.size();
  const double* it = std::lower_bound(begin, end, t);
  if (it == end) return time.size() - 1;
  if (it != begin && t - *(it - 1) < *it - t) --it;
  return it - begin;
}

}  // namespace

Table wrist_trajectory(const MocapRecording& rec, const WristTrajectoryOptions& options, const HandPoseSeries* hand) {
  if (!(options.rate > 0)) throw Error(fmt::format("rate must be positive, got {}", options.rate));
  if (!(options.radius > 0)) throw Error(fmt::format("radius must be positive, got {}", options.radius));
  if (hand && (hand->time.size() == 0 || hand->joint_angles.rows() != hand->time.size() ||
               hand->joint_angles.cols() != GloveLayout::kJoints))
    throw Error(fmt::format("hand poses '{}': {} frames of {} joint angles for {} times (expected {} angles a frame)",
                            hand->id, hand->joint_angles.rows(), hand->joint_angles.cols(), hand->time.size(),
                            GloveLayout::kJoints));
  const RigidBodyTrack& wrist = rec.body(options.wrist);
  const RigidBodyTrack& bottle = rec.body(options.bottle);
  const RigidBodyTrack& lid = rec.body(options.lid);
  struct Sample {
    double time;
    Eigen::Vector3d position;
    Eigen::Matrix3d rotation;  // wrist in the bottle's frame
  };
  std::vector<Sample> samples;
  // The lid where it sits closed, in the bottle's frame: its first tracked pose. (Closest to the
  // lid itself would be the end, when the hand holds the lid it pulled off.)
  std::optional<Eigen::Vector3d> lid_rest;
  for (Eigen::Index f = 0; f < rec.time.size(); ++f) {
    const auto k = static_cast<size_t>(f);
    if (!wrist.valid[k] || !bottle.valid[k]) continue;
    const Eigen::Quaterniond qb = orientation_at(bottle, f).normalized();
    if (!lid_rest && lid.valid[k])
      lid_rest = qb.conjugate() * (lid.position.row(f) - bottle.position.row(f)).transpose();
    samples.push_back({rec.time(f), qb.conjugate() * (wrist.position.row(f) - bottle.position.row(f)).transpose(),
                       (qb.conjugate() * orientation_at(wrist, f).normalized()).toRotationMatrix()});
  }
  double closest = std::numeric_limits<double>::infinity();
  size_t anchor_sample = 0;
  if (lid_rest)
    for (size_t i = 0; i < samples.size(); ++i) {
      const double d = (samples[i].position - *lid_rest).norm();
      if (d < closest) closest = d, anchor_sample = i;
    }
  if (!std::isfinite(closest))
    throw Error(fmt::format("mocap recording '{}': '{}' is never tracked together with '{}' and '{}'", rec.id,
                            options.lid, options.wrist, options.bottle));
  auto closed = [&](const Sample& s) {
    return hand && finger_flexion(*hand, nearest_frame(hand->time, s.time)) > options.grip_flexion;
  };
  // Where the fingers first take hold near the lid is where the robot's must.
  const Eigen::Vector3d nearest = samples[anchor_sample].position;
  for (size_t i = 0; hand && i < samples.size(); ++i)
    if (closed(samples[i]) && (samples[i].position - nearest).norm() <= options.radius) {
      anchor_sample = i;
      break;
    }
  // The heading of the wrist axis that lies flattest at the anchor: a twist-angle extraction
  // from the quaternion is unstable when the hand points down, as it does on the cap.
  const Eigen::Vector3d anchor = samples[anchor_sample].position;
  Eigen::Index axis = 0;  // 0: the wrist's x axis, 1: its y axis
  samples[anchor_sample].rotation.row(2).head<2>().cwiseAbs().minCoeff(&axis);
  std::vector<double> t, x, y, z, yaw, grip;
  double next_time = -std::numeric_limits<double>::infinity();
  for (const Sample& s : samples) {
    const Eigen::Vector3d p = s.position - anchor;
    if (s.time < next_time || p.norm() > options.radius) continue;
    next_time = s.time + 1 / options.rate;
    t.push_back(s.time);
    x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
    yaw.push_back(std::atan2(s.rotation(1, axis), s.rotation(0, axis)));
    if (hand) grip.push_back(closed(s) ? 1.0 : 0.0);
  }
  if (t.size() < 2)
    throw Error(fmt::format("mocap recording '{}': fewer than two samples of '{}' within {} m of the lid", rec.id,
                            options.wrist, options.radius));
  Eigen::VectorXd angles = Eigen::Map<const Eigen::VectorXd>(yaw.data(), static_cast<Eigen::Index>(yaw.size()));
  angles = unwrap(angles);
  const double t0 = t.front();
  for (size_t i = 0; i < t.size(); ++i) {
    t[i] -= t0;
    yaw[i] = angles(static_cast<Eigen::Index>(i)) - angles(0);
  }
  Table table;
  table.add("time", t).add("x", x).add("y", y).add("z", z).add("yaw", yaw);
  if (hand) table.add("grip", grip);
  return table;
}

}  // namespace pipeline::mocap
