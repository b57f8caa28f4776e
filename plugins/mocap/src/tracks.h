// Operations on motion-capture tracks: filling short occlusion gaps, resampling onto another
// clock, and the lid's state relative to the bottle (mirroring paper, eq. 4).
#pragma once

#include <pipe/vocab/demonstrations.h>
#include <pipe/vocab/mocap.h>
#include <pipe/vocab/object_state.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pipeline::mocap {

// Frame f's orientation as stored (w x y z), not renormalised.
Eigen::Quaterniond orientation_at(const RigidBodyTrack& track, Eigen::Index f);

// Fills every run of invalid frames no longer than max_gap seconds (measured between the
// valid frames around it) by linear interpolation of position and slerp of orientation, and
// marks it valid. Longer gaps, and gaps at either end of the recording, stay invalid.
// Returns the number of frames filled.
size_t fill_gaps(RigidBodyTrack& track, const Eigen::VectorXd& time, double max_gap);

// The track sampled at `times`: interpolated between the two frames around each time
// (slerp for orientations), valid only when both are valid; times outside the track invalid.
RigidBodyTrack resample(const RigidBodyTrack& track, const Eigen::VectorXd& track_time, const Eigen::VectorXd& times);

// Adds 2 pi steps so that consecutive angles differ by less than pi.
Eigen::VectorXd unwrap(const Eigen::VectorXd& angles);

// Per frame: d = distance from the bottle's origin to the lid's, and theta = the lid's rotation
// about the bottle's z axis relative to the first valid frame (the twist part of the relative
// rotation), unwrapped across turns. Invalid frames are interpolated from their valid
// neighbours (held at the ends); `invalid` counts them. Throws when no frame is valid.
struct LidState {
  Eigen::VectorXd distance, angle;
  size_t invalid = 0;
};
LidState lid_state(const MocapRecording& rec, const std::string& bottle, const std::string& lid);

// The mid times of inclusive frame ranges.
Eigen::VectorXd segment_mid_times(const Eigen::VectorXd& time, const Eigen::VectorXi& first, const Eigen::VectorXi& last);

// Averages per-frame values over inclusive frame ranges.
Eigen::VectorXd segment_means(const Eigen::VectorXd& values, const Eigen::VectorXi& first, const Eigen::VectorXi& last);

// Scales distance and angle of all series to [0, 1] by the set's min and max (a constant
// quantity maps to 0), recording the ranges.
void normalise(ObjectStates& states);

}  // namespace pipeline::mocap
