#include "gripper_reading.h"

namespace pipeline::baxter {

namespace {
constexpr double kTimeTolerance = 1e-9;  // s: sample times are sums of steps
}  // namespace

GripperReading::GripperReading(const SensorModel& sensor, std::mt19937_64* rng)
    : period_(sensor.gripper_period), delay_min_(sensor.gripper_delay_min), delay_max_(sensor.gripper_delay_max),
      rng_(rng), delay_(0.5 * (sensor.gripper_delay_min + sensor.gripper_delay_max)) {
  // The status stream runs on its own clock: its phase against the trial's start is arbitrary.
  if (rng_ && period_ > 0) next_status_ = std::uniform_real_distribution<double>(0, period_)(*rng_);
}

void GripperReading::command() {
  if (rng_ && delay_max_ > delay_min_) delay_ = std::uniform_real_distribution<double>(delay_min_, delay_max_)(*rng_);
}

double GripperReading::sample(double time, double actual) {
  history_.emplace_back(time, actual);
  // Keep the last entry at or before the longest delay's reach, and everything after it.
  while (history_.size() > 1 && history_[1].first <= time - delay_max_ + kTimeTolerance) history_.pop_front();
  if (!started_) {
    started_ = true;
    reported_ = actual;
    next_status_ += time;
  }
  while (time + kTimeTolerance >= next_status_) {
    // The status reports the fingers as they were `delay_` before it.
    const double seen = time - delay_;
    reported_ = history_.front().second;
    for (const auto& [t, value] : history_) {
      if (t > seen + kTimeTolerance) break;
      reported_ = value;
    }
    if (!(period_ > 0)) break;
    next_status_ += period_;
  }
  return reported_;
}

}  // namespace pipeline::baxter
