#include "gripper_reading.h"

#include <algorithm>
#include <cmath>

namespace pipeline::baxter {

namespace {
constexpr double kTimeTolerance = 1e-9;  // s: sample times are sums of steps
}  // namespace

GripperReading::GripperReading(const SensorModel& sensor, std::mt19937_64* rng)
    : period_(sensor.gripper_period), delay_min_(sensor.gripper_delay_min), delay_max_(sensor.gripper_delay_max),
      lead_(sensor.gripper_status_lead), rng_(rng) {
  // The status stream runs on its own clock: its phase against the trial's start is arbitrary.
  if (rng_ && period_ > 0) phase_ = std::uniform_real_distribution<double>(0, period_)(*rng_);
}

void GripperReading::command(double time) {
  double delay = 0.5 * (delay_min_ + delay_max_);
  if (rng_ && delay_max_ > delay_min_) delay = std::uniform_real_distribution<double>(delay_min_, delay_max_)(*rng_);
  const double due = time + delay;
  if (!(period_ > 0)) {
    start_ = due;
    return;
  }
  // The first status at or after the delay shows the fingers just started.
  const double status = phase_ + std::ceil((due - phase_) / period_ - kTimeTolerance) * period_;
  start_ = std::max(time, status - lead_);
}

bool GripperReading::acting(double time) const { return time + kTimeTolerance >= start_; }

double GripperReading::sample(double time, double actual) {
  if (!started_) {
    started_ = true;
    reported_ = actual;
    next_status_ = period_ > 0 ? phase_ + std::ceil((time - phase_) / period_ - kTimeTolerance) * period_ : time;
  } else if (time + kTimeTolerance >= next_status_) {
    // The status reads the fingers as they are when it is read (the latest status time up to
    // now); the recorder logs it with the next wrench sample.
    const double status =
        period_ > 0 ? next_status_ + std::floor((time + kTimeTolerance - next_status_) / period_) * period_ : time;
    const double f = time > previous_time_ ? std::clamp((status - previous_time_) / (time - previous_time_), 0.0, 1.0) : 1.0;
    reported_ = std::round(previous_actual_ + f * (actual - previous_actual_));
    next_status_ = period_ > 0 ? status + period_ : time;
  }
  previous_time_ = time;
  previous_actual_ = actual;
  return reported_;
}

}  // namespace pipeline::baxter
