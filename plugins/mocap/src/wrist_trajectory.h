// The demonstrator's wrist trajectory relative to the object, the input of the mirroring
// paper's trajectory-only baseline (section 4.4).
#pragma once

#include <pipe/types.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>

#include <string>

namespace pipeline::mocap {

struct WristTrajectoryOptions {
  std::string wrist = "wrist", bottle = "bottle", lid = "lid";
  double rate = 20;      // Hz of the output samples
  double radius = 0.08;  // m: samples farther than this from the anchor are left out
  double grip_flexion = 1.5;  // rad: mean index and middle flexion (MCP + PIP + DIP) of a closed hand
};

// Columns time (s, from 0), x, y, z (m) and yaw (rad): the wrist's position in the bottle's
// frame, shifted so that it is 0 where the wrist comes closest to where the lid sits closed (its
// first tracked pose: the hand is then on the cap, which is where the robot's fingertips must be), and its heading about the bottle's
// axis relative to the first sample, unwrapped. Only the manipulation is kept: samples within
// `radius` of the anchor (the reach towards the bottle and away from it is the robot's own
// approach). Frames where the wrist or the bottle is not tracked are left out. Throws when
// fewer than two samples remain.
//
// With the demonstration's hand poses (on the same clock), a column `grip` says whether the hand
// is closed there (1) or open (0): the fingers' flexion, the posture a camera-free baseline can
// see, not the forces. The hand pose nearest in time to each sample decides. The anchor is then
// where the hand first closes within `radius` of that closest point.
Table wrist_trajectory(const MocapRecording& rec, const WristTrajectoryOptions& options,
                       const HandPoseSeries* hand = nullptr);

}  // namespace pipeline::mocap
