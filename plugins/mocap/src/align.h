// Puts glove and motion-capture recordings of the same trials on one clock: each glove
// recording is paired with the mocap recording of the same id, both are cut to the time both
// were running, and every rigid body is resampled at the glove's timestamps.
#pragma once

#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>

#include <string>

namespace pipeline::mocap {

// Throws pipeline::Error naming the recording when a glove recording has no mocap partner or the
// two do not overlap in time by at least two glove frames. Segments are clipped to the overlap.
Demonstration align_recording(const GloveRecording& glove, const MocapRecording& mocap);
Demonstrations align_all(const GloveStreams& glove, const MocapRecordings& mocap);

// The mocap recording of the glove recording `id`; throws pipeline::Error listing the ids there are.
const MocapRecording& mocap_partner(const MocapRecordings& mocap, const std::string& id);
MocapRecording& mocap_partner(MocapRecordings& mocap, const std::string& id);

}  // namespace pipeline::mocap
