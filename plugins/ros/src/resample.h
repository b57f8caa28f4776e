// Unsynchronised sample streams onto one uniform clock. The glove's driver publishes its forces
// as fast as it scans the sensors and its IMU orientations every 20 ms, from two loops that
// share no clock tick, so a frame of both exists only after resampling.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline::rosbridge {

enum class Interpolation { linear, nearest };
Interpolation parse_interpolation(const std::string& name);  // "linear", "nearest"

struct SampleStream {
  std::string name;          // for messages: the topic
  std::vector<double> time;  // s, strictly increasing
  Eigen::MatrixXd values;    // one row per time
  bool quaternions = false;  // every 4 columns are a unit quaternion w x y z (slerp, not lerp)
};

struct ResampleOptions {
  double rate = 50;  // Hz of the common clock
  Interpolation method = Interpolation::linear;
  double max_gap = 0.1;  // s: a tick inside a longer gap between two samples of a stream is dropped
};

struct ResampleReport {
  size_t ticks = 0, dropped = 0;   // ticks of the clock; those inside a gap longer than max_gap
  std::vector<double> input_rate;  // per stream: samples per second over its span
  // Per kept tick, the spread (latest minus earliest) of the times of each stream's sample
  // nearest to it: how far apart in time the measurements a frame combines were taken.
  double skew_mean = 0, skew_max = 0;
};

struct Resampled {
  Eigen::VectorXd time;                 // the ticks kept, from the latest first sample on
  std::vector<Eigen::MatrixXd> values;  // per stream, one row per kept tick
  ResampleReport report;
};

// Ticks run at `rate` over the span every stream covers. Throws pipeline::Error naming `where`
// and the stream when one is empty or not increasing, when the streams do not overlap, or when
// every tick falls into a gap.
Resampled resample(const std::vector<SampleStream>& streams, const ResampleOptions& options, const std::string& where);

}  // namespace pipeline::rosbridge
