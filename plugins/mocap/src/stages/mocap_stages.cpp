#include "stages/mocap_stages.h"

#include "align.h"
#include "tracks.h"
#include "vicon_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::mocap {

void ReadVicon::run(Context& ctx) const {
  const std::filesystem::path p = ctx.has(directory) ? ctx.get(directory)->path : ctx.param(path);
  if (p.empty()) throw Error("mocap.read_vicon: give `path` or connect `directory`");
  const std::vector<std::string> names = ctx.param(bodies);
  MocapRecordings out;
  for (const auto& file : list_vicon_files(p)) {
    ctx.check_cancelled();
    MocapRecording rec = read_vicon_csv(file, names);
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

void Align::run(Context& ctx) const { ctx.set(demonstrations, align_all(*ctx.get(glove), *ctx.get(mocap))); }

void ObjectState::run(Context& ctx) const {
  const auto demos = ctx.get(demonstrations);
  std::string mode = ctx.param(segments);
  if (mode == "auto") mode = ctx.has(force_types) ? "force" : "action";
  std::shared_ptr<const ForceTypes> types;
  if (mode == "force") {
    if (!ctx.has(force_types)) throw Error("segments: force needs the input 'force_types'");
    types = ctx.get(force_types);
  }
  ObjectStates out;
  out.per_segment = mode != "frame";
  for (size_t di = 0; di < demos->demos.size(); ++di) {
    const Demonstration& d = demos->demos[di];
    const LidState s = lid_state(d.mocap, ctx.param(bottle), ctx.param(lid));
    if (s.invalid)
      ctx.log().warn("{}: {} frames without both bottle and lid poses, interpolated", d.id, s.invalid);
    ObjectStateSeries series;
    series.demo_id = d.id;
    if (mode == "frame") {
      series.time = d.glove.time;
      series.distance = s.distance;
      series.angle = s.angle;
    } else {
      std::vector<int> first, last, type;
      if (mode == "force") {
        const auto it = std::find(types->demo_ids.begin(), types->demo_ids.end(), d.id);
        if (it == types->demo_ids.end()) throw Error(fmt::format("input 'force_types' has no demonstration '{}'", d.id));
        const int index = static_cast<int>(it - types->demo_ids.begin());
        for (const ForceSegment& seg : types->segments)
          if (seg.demo == index) {
            first.push_back(seg.first_frame);
            last.push_back(seg.last_frame);
            type.push_back(seg.type);
          }
      } else {
        if (d.segments.empty())
          throw Error(fmt::format("demonstration '{}' has no ground-truth segmentation (use segments: frame or force)", d.id));
        for (const ActionSegment& seg : d.segments) {
          // The frames whose timestamps fall in [t_begin, t_end).
          const double* b = std::lower_bound(d.glove.time.data(), d.glove.time.data() + d.glove.time.size(), seg.t_begin);
          const double* e = std::lower_bound(d.glove.time.data(), d.glove.time.data() + d.glove.time.size(), seg.t_end);
          if (e == b) continue;
          first.push_back(static_cast<int>(b - d.glove.time.data()));
          last.push_back(static_cast<int>(e - d.glove.time.data()) - 1);
          type.push_back(human_action_index(seg.action));  // the action, in the 13-entry index
        }
      }
      series.first_frame = Eigen::Map<const Eigen::VectorXi>(first.data(), static_cast<Eigen::Index>(first.size()));
      series.last_frame = Eigen::Map<const Eigen::VectorXi>(last.data(), static_cast<Eigen::Index>(last.size()));
      series.force_type = Eigen::Map<const Eigen::VectorXi>(type.data(), static_cast<Eigen::Index>(type.size()));
      series.distance = segment_means(s.distance, series.first_frame, series.last_frame);
      series.angle = segment_means(s.angle, series.first_frame, series.last_frame);
      series.time.resize(series.first_frame.size());
      for (Eigen::Index i = 0; i < series.time.size(); ++i)
        series.time(i) = 0.5 * (d.glove.time(series.first_frame(i)) + d.glove.time(series.last_frame(i)));
    }
    out.demos.push_back(std::move(series));
  }
  if (ctx.param(normalise)) mocap::normalise(out);
  ctx.set(states, std::move(out));
}

}  // namespace pipeline::mocap
