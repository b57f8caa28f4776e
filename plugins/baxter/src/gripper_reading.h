// The gripper reading as the recordings log it: the recorder writes, with every wrench sample,
// the last gripper status it heard (notes/baxter-actions.md section 5). That status comes every
// `gripper_period` s and shows a command late: by a delay drawn anew with each command.
#pragma once

#include <pipe/vocab/bottle_world.h>

#include <deque>
#include <random>
#include <utility>

namespace pipeline::baxter {

class GripperReading {
 public:
  // rng == nullptr: the middle of the delay range, and a status due at the first sample.
  GripperReading(const SensorModel& sensor, std::mt19937_64* rng);
  // A new gripper command: it shows in the reading after its own delay.
  void command();
  // The reading logged at `time` (s, increasing from call to call) when the fingers read `actual`.
  double sample(double time, double actual);

 private:
  double period_, delay_min_, delay_max_;
  std::mt19937_64* rng_;
  double delay_;
  double next_status_ = 0;
  bool started_ = false;
  double reported_ = 0;
  std::deque<std::pair<double, double>> history_;  // (time, actual reading), as far back as a delay reaches
};

}  // namespace pipeline::baxter
