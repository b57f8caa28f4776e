#include "align.h"

#include "tracks.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>

namespace pipeline::mocap {

Demonstration align_recording(const GloveRecording& glove, const MocapRecording& mocap) {
  if (glove.time.size() == 0 || mocap.time.size() == 0)
    throw Error(fmt::format("recording '{}': empty glove or mocap stream", glove.id));
  const double begin = std::max(glove.time(0), mocap.time(0));
  const double end = std::min(glove.time(glove.time.size() - 1), mocap.time(mocap.time.size() - 1));
  Eigen::Index first = 0, last = glove.time.size() - 1;
  while (first < glove.time.size() && glove.time(first) < begin) ++first;
  while (last >= 0 && glove.time(last) > end) --last;
  if (last - first + 1 < 2)
    throw Error(fmt::format("recording '{}': the glove ({:.3f}..{:.3f} s) and mocap ({:.3f}..{:.3f} s) streams do not "
                            "overlap",
                            glove.id, glove.time(0), glove.time(glove.time.size() - 1), mocap.time(0),
                            mocap.time(mocap.time.size() - 1)));
  const Eigen::Index n = last - first + 1;
  Demonstration d;
  d.id = glove.id;
  d.bottle = glove.info.value("bottle", "");
  d.strategy = glove.info.value("strategy", "");
  d.glove.id = glove.id;
  d.glove.info = glove.info;
  d.glove.time = glove.time.segment(first, n);
  d.glove.quaternions = glove.quaternions.middleRows(first, n);
  d.glove.voltages = glove.voltages.middleRows(first, n);
  d.glove.force_unit = glove.force_unit;
  const double t0 = d.glove.time(0), t1 = d.glove.time(n - 1);
  for (const ActionSegment& s : glove.segments) {
    if (s.t_end <= t0 || s.t_begin >= t1) continue;
    d.segments.push_back({s.action, std::max(s.t_begin, t0), std::min(s.t_end, t1)});
  }
  d.glove.segments = d.segments;
  d.mocap.id = mocap.id;
  d.mocap.time = d.glove.time;
  for (const RigidBodyTrack& body : mocap.bodies) d.mocap.bodies.push_back(resample(body, mocap.time, d.glove.time));
  return d;
}

const MocapRecording& mocap_partner(const MocapRecordings& mocap, const std::string& id) {
  auto it = std::find_if(mocap.recordings.begin(), mocap.recordings.end(), [&](const MocapRecording& m) { return m.id == id; });
  if (it == mocap.recordings.end()) {
    std::string known;
    for (const MocapRecording& m : mocap.recordings) known += (known.empty() ? "" : ", ") + m.id;
    throw Error(fmt::format("glove recording '{}' has no mocap recording of the same id (mocap has: {})", id, known));
  }
  return *it;
}

MocapRecording& mocap_partner(MocapRecordings& mocap, const std::string& id) {
  return const_cast<MocapRecording&>(mocap_partner(static_cast<const MocapRecordings&>(mocap), id));
}

Demonstrations align_all(const GloveStreams& glove, const MocapRecordings& mocap) {
  Demonstrations out;
  for (const GloveRecording& g : glove.recordings) out.demos.push_back(align_recording(g, mocap_partner(mocap, g.id)));
  return out;
}

}  // namespace pipeline::mocap
