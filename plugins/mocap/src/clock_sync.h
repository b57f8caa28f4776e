// Puts a Vicon recording on the glove's clock from the data itself. The glove's palm IMU and the
// Vicon body on the back of the hand (`wrist`) are fixed to the same rigid hand, so they turn
// together: the magnitude of their angular velocity is the same signal, whatever the IMU's mount
// and whatever the two world frames (a constant rotation of either frame leaves it unchanged).
// The clock offset is the lag that maximises the Pearson correlation of the two angular speeds,
// searched within +-max_lag on a grid of `step` and refined below it by a parabola through the
// peak and its neighbours.
//
// Quality: the peak's correlation r, and the best other local maximum r2 farther than
// `separation` from it (a second lag that explains the data nearly as well: a steady rhythm of
// turns). The side peak is judged by the variance each lag leaves unexplained, the ratio
// (1 - r2^2) / (1 - r^2): an F ratio of the two fits' residual variances. Both are reported; too
// low a peak, or a side peak whose residual ratio is below min_residual_ratio, is an error.
#pragma once

#include <pipe/types.h>
#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>

#include <string>
#include <vector>

namespace pipeline::mocap {

struct ClockSyncOptions {
  std::string body = "wrist";   // the rigid body fixed to the back of the hand
  double max_lag = 5;           // s, the largest |offset| searched
  double window = 0.1;          // s, baseline of the angular speed (rotation from t - w/2 to t + w/2)
  double step = 0.005;          // s, spacing of the lag grid
  double min_overlap = 0.5;     // at a lag, the paired samples as a fraction of the shorter stream's
  double min_correlation = 0.5; // below it the peak is not accepted
  double min_residual_ratio = 2; // a side peak leaving less than this times the peak's unexplained variance is ambiguous
  double separation = 0.5;      // s, how far from the peak a side peak is looked for
};

struct ClockOffset {
  std::string id;
  double offset = 0;       // s, added to the mocap clock: glove time = mocap time + offset
  double correlation = 0;  // Pearson correlation of the angular speeds at the peak
  double side_peak = 0;    // the best other local maximum's correlation (0 when there is none)
  double side_offset = 0;  // s, where it is
  double residual_ratio = 0;  // (1 - side^2) / (1 - peak^2), the latter floored at machine epsilon
  size_t samples = 0;      // pairs of samples at the peak
};

// The offset of `mocap` relative to `glove`. Throws pipeline::Error naming the recording when
// the body is missing, the streams do not overlap by min_overlap at any lag within max_lag, the
// best lag is at the edge of the search (the offset may lie beyond max_lag), the
// peak's correlation is below min_correlation, or the side peak's residual ratio below
// min_residual_ratio.
ClockOffset estimate_clock_offset(const GloveRecording& glove, const MocapRecording& mocap, const ClockSyncOptions& options);

// Each glove recording's mocap partner (same id) shifted onto the glove's clock; one estimate
// per glove recording, in their order.
std::vector<ClockOffset> synchronise(const GloveStreams& glove, MocapRecordings& mocap, const ClockSyncOptions& options);

// One row per estimate: id, offset, correlation, side_peak, side_offset, residual_ratio, samples.
Table offsets_table(const std::vector<ClockOffset>& offsets);

}  // namespace pipeline::mocap
