#include <pipe/error.h>
#include <pipe/vocab/mocap.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

const RigidBodyTrack& MocapRecording::body(const std::string& name) const {
  for (const RigidBodyTrack& track : bodies)
    if (track.name == name) return track;
  std::string known;
  for (const RigidBodyTrack& track : bodies) known += (known.empty() ? "" : ", ") + track.name;
  throw Error(fmt::format("mocap recording '{}' has no rigid body '{}' (it has: {})", id, name, known));
}

MocapRecordings::~MocapRecordings() = default;

}  // namespace v0
}  // namespace pipeline
