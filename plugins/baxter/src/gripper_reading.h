// The gripper's timing as the recordings show it. The Robotiq driver (ros-industrial robotiq,
// SModelTcpNode: read the status, publish it, sleep 0.05 s, send the latest command, sleep 0.05 s)
// polls the gripper every `gripper_period` s and sends a command only in its loop, and the recorder
// writes, with every wrench sample, the last status it heard (notes/baxter-actions.md section 5).
// So a command moves the fingers late, in step with the status clock, and each status reads the
// fingers as they are: the first status that shows a command comes `gripper_delay_min..max` plus
// the wait for the next status after it, and the fingers started `gripper_status_lead` before it.
#pragma once

#include <pipe/vocab/bottle_world.h>

#include <random>

namespace pipeline::baxter {

class GripperReading {
 public:
  // rng == nullptr: the middle of the delay range, and a status due at time 0.
  GripperReading(const SensorModel& sensor, std::mt19937_64* rng);
  // A new gripper command at `time` (s): it replaces any command the fingers have not started on
  // (the driver sends only the latest).
  void command(double time);
  // Whether the fingers act on the latest command at `time`.
  bool acting(double time) const;
  // The reading logged at `time` (s, increasing from call to call) when the fingers read `actual`.
  double sample(double time, double actual);

 private:
  double period_, delay_min_, delay_max_, lead_;
  std::mt19937_64* rng_;
  double phase_ = 0;        // s, the time of one status: they come every period_ from it
  double start_ = 0;        // s, when the fingers start on the latest command
  double next_status_ = 0;  // s
  bool started_ = false;
  double reported_ = 0;
  double previous_time_ = 0, previous_actual_ = 0;  // the last sample: a status between samples reads between them
};

}  // namespace pipeline::baxter
