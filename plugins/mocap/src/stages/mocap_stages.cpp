#include "stages/mocap_stages.h"

#include "align.h"
#include "clock_sync.h"
#include "tracks.h"
#include "vicon_csv.h"
#include "wrist_trajectory.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::mocap {

void ReadVicon::run(Context& ctx) const {
  const std::filesystem::path p = ctx.has(directory) ? ctx.get(directory)->path : ctx.param(path);
  if (p.empty()) throw Error("mocap.read_vicon: give `path` or connect `directory`");
  const std::vector<std::string> names = ctx.param(bodies), kinds = ctx.param(sections);
  MocapRecordings out;
  for (const auto& file : list_vicon_files(p)) {
    ctx.check_cancelled();
    MocapRecording rec = read_vicon_csv(file, names, kinds);
    for (RigidBodyTrack& body : rec.bodies) {
      const size_t filled = fill_gaps(body, rec.time, ctx.param(max_gap));
      const auto lost = static_cast<size_t>(std::count(body.valid.begin(), body.valid.end(), false));
      if (filled || lost)
        ctx.log().info("{} '{}': {} occluded frames filled, {} left invalid", rec.id, body.name, filled, lost);
    }
    out.recordings.push_back(std::move(rec));
  }
  ctx.set(recordings, std::move(out));
}

void Align::run(Context& ctx) const {
  const auto streams = ctx.get(glove);
  MocapRecordings shifted = *ctx.get(mocap);
  std::vector<ClockOffset> found;
  if (ctx.param(sync) == "imu") {
    ClockSyncOptions o;
    o.body = ctx.param(sync_body), o.max_lag = ctx.param(max_lag), o.window = ctx.param(window), o.step = ctx.param(step);
    o.min_correlation = ctx.param(min_correlation), o.min_residual_ratio = ctx.param(min_residual_ratio);
    o.separation = ctx.param(separation), o.min_overlap = ctx.param(min_overlap);
    found = synchronise(*streams, shifted, o);
    for (const ClockOffset& c : found)
      ctx.log().info("{}: mocap clock offset {:+.4f} s (correlation {:.4f}; side peak {:.3f} at {:+.3f} s, residual ratio "
                     "{:.1f}; {} samples)", c.id, c.offset, c.correlation, c.side_peak, c.side_offset, c.residual_ratio, c.samples);
  } else {
    for (const GloveRecording& g : streams->recordings) {
      ClockOffset unestimated;
      unestimated.id = g.id;
      found.push_back(unestimated);
    }
  }
  ctx.set(demonstrations, align_all(*streams, shifted));
  ctx.set(offsets, offsets_table(found));
}

void ObjectState::run(Context& ctx) const {
  const auto demos = ctx.get(demonstrations);
  const bool per_frame = ctx.param(segments) == "frame";
  ObjectStates out;
  out.per_segment = !per_frame;
  for (const Demonstration& d : demos->demos) {
    const LidState s = lid_state(d.mocap, ctx.param(bottle), ctx.param(lid));
    if (s.invalid) ctx.log().warn("{}: {} frames without both bottle and lid poses, interpolated", d.id, s.invalid);
    ObjectStateSeries series;
    series.demo_id = d.id;
    if (per_frame) {
      series.time = d.glove.time;
      series.distance = s.distance;
      series.angle = s.angle;
    } else {
      if (d.segments.empty())
        throw Error(fmt::format("demonstration '{}' has no ground-truth segmentation (use segments: frame)", d.id));
      std::vector<int> first, last, type;
      const double* t = d.glove.time.data();
      const double* t_end = t + d.glove.time.size();
      for (const ActionSegment& seg : d.segments) {
        // The frames whose timestamps fall in [t_begin, t_end).
        const double* b = std::lower_bound(t, t_end, seg.t_begin);
        const double* e = std::lower_bound(t, t_end, seg.t_end);
        if (e == b) continue;
        first.push_back(static_cast<int>(b - t));
        last.push_back(static_cast<int>(e - t) - 1);
        type.push_back(human_action_index(seg.action));  // the action, in the 13-entry index
      }
      series.first_frame = Eigen::Map<const Eigen::VectorXi>(first.data(), static_cast<Eigen::Index>(first.size()));
      series.last_frame = Eigen::Map<const Eigen::VectorXi>(last.data(), static_cast<Eigen::Index>(last.size()));
      series.force_type = Eigen::Map<const Eigen::VectorXi>(type.data(), static_cast<Eigen::Index>(type.size()));
      series.distance = segment_means(s.distance, series.first_frame, series.last_frame);
      series.angle = segment_means(s.angle, series.first_frame, series.last_frame);
      series.time = segment_mid_times(d.glove.time, series.first_frame, series.last_frame);
    }
    out.demos.push_back(std::move(series));
  }
  if (ctx.param(normalise)) mocap::normalise(out);
  ctx.set(states, std::move(out));
}

void SegmentStates::run(Context& ctx) const {
  const auto frames = ctx.get(states);
  const auto types = ctx.get(force_types);
  if (frames->per_segment || frames->normalised)
    throw Error("input 'states' must be per frame and not normalised (mocap.object_state with segments: frame, "
                "normalise: false)");
  ObjectStates out;
  out.per_segment = true;
  for (const ObjectStateSeries& f : frames->demos) {
    const auto it = std::find(types->demo_ids.begin(), types->demo_ids.end(), f.demo_id);
    if (it == types->demo_ids.end()) throw Error(fmt::format("input 'force_types' has no demonstration '{}'", f.demo_id));
    const int index = static_cast<int>(it - types->demo_ids.begin());
    std::vector<int> first, last, type;
    for (const ForceSegment& seg : types->segments)
      if (seg.demo == index) {
        first.push_back(seg.first_frame);
        last.push_back(seg.last_frame);
        type.push_back(seg.type);
      }
    ObjectStateSeries s;
    s.demo_id = f.demo_id;
    s.first_frame = Eigen::Map<const Eigen::VectorXi>(first.data(), static_cast<Eigen::Index>(first.size()));
    s.last_frame = Eigen::Map<const Eigen::VectorXi>(last.data(), static_cast<Eigen::Index>(last.size()));
    s.force_type = Eigen::Map<const Eigen::VectorXi>(type.data(), static_cast<Eigen::Index>(type.size()));
    s.distance = segment_means(f.distance, s.first_frame, s.last_frame);
    s.angle = segment_means(f.angle, s.first_frame, s.last_frame);
    s.time = segment_mid_times(f.time, s.first_frame, s.last_frame);
    out.demos.push_back(std::move(s));
  }
  if (ctx.param(normalise)) mocap::normalise(out);
  ctx.set(segment_states, std::move(out));
}

void WristTrajectory::run(Context& ctx) const {
  const auto demos = ctx.get(demonstrations);
  const std::string id = ctx.param(demonstration);
  const Demonstration* chosen = nullptr;
  for (const Demonstration& d : demos->demos)
    if (id.empty() || d.id == id) {
      chosen = &d;
      break;
    }
  if (!chosen)
    throw Error(id.empty() ? std::string("input 'demonstrations' is empty")
                           : fmt::format("input 'demonstrations' has no demonstration '{}'", id));
  WristTrajectoryOptions options;
  options.wrist = ctx.param(wrist), options.bottle = ctx.param(bottle), options.lid = ctx.param(lid);
  options.rate = ctx.param(rate), options.radius = ctx.param(radius), options.grip_flexion = ctx.param(grip_flexion);
  const HandPoseSeries* hand = nullptr;
  std::shared_ptr<const HandPoses> poses;
  if (ctx.has(hands)) {
    poses = ctx.get(hands);
    for (const HandPoseSeries& h : poses->recordings)
      if (h.id == chosen->id) hand = &h;
    if (!hand) throw Error(fmt::format("input 'hands' has no hand poses of demonstration '{}'", chosen->id));
  }
  Table table = wrist_trajectory(chosen->mocap, options, hand);
  ctx.log().info("{}: {} wrist samples over {:.1f} s", chosen->id, table.rows(), table.numbers("time").back());
  ctx.set(trajectory, std::move(table));
}

}  // namespace pipeline::mocap
