#include "stream_windows.h"

#include "recording_lookup.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::glove {

namespace {

constexpr int kFrames = 19, kLinkFrame = 4;
static_assert(kFrames * 7 == HumanWindows::kPoseWidth);
static_assert(kFrames - kLinkFrame == GloveLayout::kImus);

void put_pose(Eigen::VectorXd& row, int frame, const Eigen::Vector3d& p, Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  row.segment<7>(7 * frame) << p, q.x(), q.y(), q.z(), q.w();
}

void put_pose(Eigen::VectorXd& row, int frame, const Eigen::Isometry3d& t) {
  put_pose(row, frame, t.translation(), Eigen::Quaterniond(t.linear()));
}

// The tracked frame nearest to `f` within `max_gap` seconds of it, or -1.
Eigen::Index nearest_tracked(const RigidBodyTrack& track, const Eigen::VectorXd& time, Eigen::Index f, double max_gap) {
  Eigen::Index best = -1;
  double best_gap = std::numeric_limits<double>::infinity();
  for (Eigen::Index g = 0; g < time.size(); ++g) {
    const double gap = std::abs(time(g) - time(f));
    if (track.valid[static_cast<size_t>(g)] && gap <= max_gap && gap < best_gap) best = g, best_gap = gap;
  }
  return best;
}

}  // namespace

Eigen::VectorXd window_features(const Eigen::Isometry3d& palm_in_world, const Eigen::Isometry3d& bottle_in_world,
                                const Eigen::Isometry3d& lid_in_world, const Eigen::VectorXd& links,
                                const Eigen::VectorXd& forces, const StreamWindowOptions& o) {
  if (links.size() != 7 * GloveLayout::kImus || forces.size() != HumanWindows::kForceWidth)
    throw Error(fmt::format("window features need {} link pose values and {} forces, got {} and {}",
                            7 * GloveLayout::kImus, HumanWindows::kForceWidth, links.size(), forces.size()));
  Eigen::VectorXd row(HumanWindows::kFeatures);
  const Eigen::Isometry3d world_to_palm = palm_in_world.inverse();
  put_pose(row, 0, palm_in_world);
  put_pose(row, 1, world_to_palm * bottle_in_world);
  put_pose(row, 2, world_to_palm * lid_in_world);
  put_pose(row, 3, o.wrist_body_in_palm);
  for (int l = 0; l < GloveLayout::kImus; ++l) {
    const Eigen::Matrix<double, 7, 1> v = links.segment<7>(7 * l);
    put_pose(row, kLinkFrame + l, v.head<3>(), Eigen::Quaterniond(v(3), v(4), v(5), v(6)).normalized());
  }
  row.tail(HumanWindows::kForceWidth) = o.force_scale * forces;
  return row;
}

HumanWindows stream_windows(const Demonstrations& demonstrations, const HandPoses& poses, const HandForces& forces,
                            const StreamWindowOptions& o) {
  std::vector<Eigen::VectorXd> pre, post;
  std::vector<int> action, next;
  std::vector<double> pre_time, post_time;
  std::vector<int> pre_frame, post_frame;
  HumanWindows out;
  for (const Demonstration& d : demonstrations.demos) {
    if (d.segments.empty())
      throw Error(fmt::format("demonstration '{}' has no action segments: windows are cut by them", d.id));
    const HandPoseSeries& ps = find_series(poses.recordings, d.id, "poses");
    const HandForceSeries& fs = find_series(forces.recordings, d.id, "forces");
    const Eigen::VectorXd& time = d.glove.time;
    const Eigen::Index n = time.size();
    const Eigen::Index po = offset_of(ps.time, time(0), "poses", d.id), fo = offset_of(fs.time, time(0), "forces", d.id);
    if (po + n > ps.time.size() || fo + n > fs.time.size())
      throw Error(fmt::format("recording '{}': forces or poses are shorter than the demonstration", d.id));
    const RigidBodyTrack &wrist = d.mocap.body(o.wrist), &bottle = d.mocap.body(o.bottle), &lid = d.mocap.body(o.lid);
    auto features = [&](Eigen::Index f, const ActionSegment& s) {
      auto pose = [&](const RigidBodyTrack& track, const std::string& body) {
        const Eigen::Index g = nearest_tracked(track, time, f, o.max_pose_gap);
        if (g < 0)
          throw Error(fmt::format("demonstration '{}', action '{}' at {:.3f} s: body '{}' is untracked for more than "
                                  "max_pose_gap = {} s",
                                  d.id, s.action, time(f), body, o.max_pose_gap));
        return pose_at(track, g);
      };
      // The wrist body is fixed on the back of the hand: the palm is that body moved by its offset.
      const Eigen::Isometry3d palm = pose(wrist, o.wrist) * o.wrist_body_in_palm.inverse();
      return window_features(palm, pose(bottle, o.bottle), pose(lid, o.lid), ps.link_poses.row(po + f).transpose(),
                             fs.force.row(fo + f).transpose(), o);
    };
    std::vector<ActionSegment> segments = d.segments;
    std::stable_sort(segments.begin(), segments.end(),
                     [](const ActionSegment& a, const ActionSegment& b) { return a.t_begin < b.t_begin; });
    for (size_t k = 0; k < segments.size(); ++k) {
      const ActionSegment& s = segments[k];
      const int a = human_action_index(s.action);
      if (a <= 0)
        throw Error(fmt::format("demonstration '{}', segment {} ({:.3f}-{:.3f} s): '{}' is not an action of the "
                                "13-entry vocabulary",
                                d.id, k, s.t_begin, s.t_end, s.action));
      const Eigen::Index first = std::lower_bound(time.data(), time.data() + n, s.t_begin) - time.data();
      const Eigen::Index last = (std::lower_bound(time.data(), time.data() + n, s.t_end) - time.data()) - 1;
      if (first >= n || last < first)
        throw Error(fmt::format("demonstration '{}', segment {} ('{}', {:.3f}-{:.3f} s) holds no glove frame", d.id, k,
                                s.action, s.t_begin, s.t_end));
      pre.push_back(features(first, s));
      post.push_back(features(last, s));
      action.push_back(a);
      next.push_back(k + 1 < segments.size() ? human_action_index(segments[k + 1].action) : 0);
      pre_time.push_back(time(first));
      post_time.push_back(time(last));
      pre_frame.push_back(static_cast<int>(first));
      post_frame.push_back(static_cast<int>(last));
      out.source.push_back(d.id);
      out.demonstration.push_back(d.id);
    }
  }
  const auto pairs = static_cast<Eigen::Index>(pre.size());
  out.pre.resize(pairs, HumanWindows::kFeatures);
  out.post.resize(pairs, HumanWindows::kFeatures);
  for (Eigen::Index i = 0; i < pairs; ++i) {
    out.pre.row(i) = pre[static_cast<size_t>(i)].transpose();
    out.post.row(i) = post[static_cast<size_t>(i)].transpose();
  }
  out.action = Eigen::Map<const Eigen::VectorXi>(action.data(), pairs);
  out.next_action = Eigen::Map<const Eigen::VectorXi>(next.data(), pairs);
  out.pre_time = Eigen::Map<const Eigen::VectorXd>(pre_time.data(), pairs);
  out.post_time = Eigen::Map<const Eigen::VectorXd>(post_time.data(), pairs);
  out.pre_frame = Eigen::Map<const Eigen::VectorXi>(pre_frame.data(), pairs);
  out.post_frame = Eigen::Map<const Eigen::VectorXi>(post_frame.data(), pairs);
  return out;
}

}  // namespace pipeline::glove
