// The simulated demonstrator: a human opening a medicine bottle while wearing the tactile glove
// under motion capture, for users without recordings.
//
// A demonstration is scripted as the action sequence the real recordings show (grammar/
// sentences.txt): approach, then strokes of (push | pinch | grasp_right), twist, (neutral |
// unpinch | ungrasp_right), move, until the lid is loose, then grasp_right and pull. A
// 200 Hz physics loop turns the hand's motion into lid motion under the bottle's lock:
//   - push-and-twist lock: the lid turns with the hand only while the axial downward force on
//     its top exceeds the lock's threshold (otherwise the ratchet slips);
//   - pinch-and-twist lock: only while the tabs on its side are squeezed above the threshold;
//   - no lock: whenever the grip's friction torque exceeds the thread's resisting torque.
// The thread lets go after `release_turns` of lid rotation; the lid then comes off when the
// gripping hand pulls it up. Contacts are geometric: a sensor presses on the lid only where the
// hand pose puts it on the lid's surface.
//
// Outputs are the raw recordings a real session leaves: glove streams at 40 Hz (IMU quaternions
// with drift and noise, Velostat voltages through the inverse calibration law with noise), Vicon
// poses of wrist, bottle and lid at 100 Hz with occlusion gaps, and the ground-truth
// segmentation. Everything is drawn from the given seed.
#pragma once

#include "calibration.h"
#include "hand_model.h"
#include "mesh_tools.h"

#include <pipe/vocab/glove.h>
#include <pipe/vocab/mocap.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline::glove {

enum class Lock { None, PushTwist, PinchTwist };
enum class Strategy { Twist, PushTwist, PinchTwist };
Strategy parse_strategy(const std::string& name);  // "twist", "push_twist", "pinch_twist"
const char* to_string(Strategy s);

struct BottleLock {
  Lock lock = Lock::None;
  double threshold = 0;          // N: axial push (push lock) or tab squeeze (pinch lock)
  double release_turns = 0.75;   // lid rotation that frees the thread
  double resisting_torque = 0.12;  // N m, thread friction while engaged
};
// The locks of the papers' bottles: 1, 3, 4 push-and-twist, 2 pinch-and-twist, 5 none.
BottleLock bottle_lock(const std::string& bottle);

struct SimulationOptions {
  double glove_rate = 40;        // Hz
  double mocap_rate = 100;       // Hz
  double voltage_noise = 0.004;  // V, standard deviation
  double imu_noise_deg = 0.2;    // per-sample orientation noise
  double imu_drift_deg_per_s = 0.05;  // standard deviation of each IMU's yaw drift rate
  double mocap_noise_mm = 0.2;
  double gap_rate = 0.2;         // occlusions per second per body (twice that on the lid)
  double max_gap = 0.3;          // s, longest occlusion drawn
  double mocap_offset = 0.0;     // s, glove clock time of the first Vicon frame minus the glove's
  int max_strokes = 8;           // the demonstrator gives up after this many twists
  double friction = 0.8;         // hand-lid friction coefficient
};

struct SimulatedDemo {
  GloveRecording glove;
  MocapRecording mocap;   // wrist, bottle, lid; validity marks the occlusion gaps
  bool opened = false;
  double lid_turns = 0;   // total lid rotation, turns
  Eigen::VectorXd physics_time, lid_angle, axial_force, squeeze_force;  // 200 Hz trace
};

SimulatedDemo simulate_demo(const std::string& id, const BottleGeometry& bottle, const BottleLock& lock,
                            Strategy strategy, const HandModel& hand, const GloveCalibration& calibration,
                            const SimulationOptions& options, uint64_t seed);

}  // namespace pipeline::glove
