#include "world_config.h"

#include "bottle_sim.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>

namespace pipeline::baxter {

namespace {

// Cap diameters follow from the closed gripper readings of robot/*.csv (gPOA 98 on bottle64,
// 135 on bottle68, 115 on bottle69, with 12 = open = 85 mm and 255 = closed; robot_feb17/ reads 98
// and 114 on the same caps). The reading is the opening of the compressed pads: the cap is wider
// by their compression.
double diameter_from_reading(double reading) {
  return 0.085 * (1.0 - (reading - 12.0) / (255.0 - 12.0)) + kPadCompression;
}

BottleSpec push_bottle(std::string paper, int number, std::string description, std::string recording, double diameter,
                       double threshold, double release) {
  BottleSpec b;
  b.paper = std::move(paper);
  b.number = number;
  b.description = std::move(description);
  b.recording = std::move(recording);
  b.lock = LockType::PushAndTwist;
  b.cap_diameter = diameter;
  b.push_threshold = threshold;
  b.release_angle = release;
  return b;
}

}  // namespace

BottleWorld default_world() {
  BottleWorld w;
  const double d64 = diameter_from_reading(98), d68 = diameter_from_reading(135), d69 = diameter_from_reading(115);
  // Compatibility paper (section VI-A, Fig. 3): 1, 3, 4 push-and-twist, 2 pinch-and-twist, 5 no lock.
  // Bottle 1 needs two push-and-twist turns (discussion c): its release angle exceeds one twist.
  // bottle64 of robot/*.csv needed two push-twist cycles in every recording: it is Bottle 1.
  w.bottles.push_back(push_bottle("compatibility", 1, "push-and-twist, needs two turns", "bottle64", d64, 3.0, 4.2));
  BottleSpec pinch;
  pinch.paper = "compatibility";
  pinch.number = 2;
  pinch.description = "pinch-and-twist: squeeze the two tabs while turning";
  pinch.recording = "bottle68";
  pinch.lock = LockType::PinchAndTwist;
  pinch.cap_diameter = d68;
  // Not measured: the squeeze the tabs need lies between the grasp's 100 N and the gripper's
  // 235 N maximum (the pinch), because the papers have a grasp fail where a pinch opens this
  // bottle (IROS'17 discussion b); the lugs clear after part of the first squeezed turn (the
  // human sequence re-grips with grasp_right for the second twist).
  pinch.pinch_threshold = 160;
  pinch.tab_half_width = 0.35;
  pinch.unlock_angle = 0.8;
  pinch.release_angle = 2.2;
  w.bottles.push_back(pinch);
  w.bottles.push_back(push_bottle("compatibility", 3, "push-and-twist", "", 0.052, 3.0, 2.2));
  w.bottles.push_back(push_bottle("compatibility", 4, "push-and-twist, smaller cap", "", 0.046, 3.5, 2.2));
  BottleSpec plain;
  plain.paper = "compatibility";
  plain.number = 5;
  plain.description = "no safety lock";
  plain.recording = "bottle69";
  plain.cap_diameter = d69;
  plain.release_angle = 2.2;
  w.bottles.push_back(plain);
  // Mirroring paper (section 4.4): its Bottle 1 is the demonstrated push-to-open bottle, Bottle 2
  // another push-to-open bottle of a different shape and size, Bottle 3 one without a lock.
  w.bottles.push_back(push_bottle("mirroring", 1, "demonstrated push-to-open bottle", "bottle64", d64, 3.0, 2.2));
  BottleSpec m2 = push_bottle("mirroring", 2, "push-to-open, different shape and size", "", 0.044, 3.5, 2.6);
  m2.cap_height = 0.016;
  w.bottles.push_back(m2);
  BottleSpec m3 = plain;
  m3.paper = "mirroring";
  m3.number = 3;
  m3.recording = "";
  m3.cap_diameter = 0.052;
  w.bottles.push_back(m3);
  // The wound-up wrist torque of the recordings' twists (Tz about 1.5 N m above its rest value:
  // bottle69 holds 1.85 N m after its twists against 0.30 before, bottle64's twists level off
  // near 1.9 against 0.4 while pushed). bottle68's pinch twists leave 1.71 N m against 0.39 in the
  // pinch before them: its thread turns with 1.3 (robot/; the February day has no pinch bottle).
  for (auto& b : w.bottles) b.thread_torque = 1.5;
  w.bottles[1].thread_torque = 1.3;
  // The pinch bottle's tabs are nearly straight: 1 N of chamfer force at the pinch's 235 N, the
  // axial force of the recorded pinches on bottle68.
  w.bottles[1].taper = 1.0 / 235;
  w.bottles[4].taper = 0.005;  // the plain cap is cylindrical
  w.bottles[7].taper = 0.005;

  // Sensor model calibrated on robot/*.csv: the offset is the mean reading at the cap with the
  // gripper open and no contact ('move' segments, all three bottles), less the gravity term of
  // the payload error in that (tool down) orientation.
  w.physics.arm_stiffness = 450;
  SensorModel& s = w.sensor;
  s.payload_error = 0.3;
  s.payload_lever = Eigen::Vector3d(0, 0, 0.05);
  const double gravity_z = s.payload_error * 9.81;  // tool z down: the error reads +m g on Fz
  // Before and after a twist (w2 = 0 and -3 rad) Fx reads 0.4 N apart: a force error of 0.2 N
  // fixed in the base frame. (Fy's 2.4 and -0.5 N, once read as such an error of 1.45 N, come
  // and go with the wrist's wind-up, torque_coupling below: within the twists Fy follows Tz, and
  // it returns with Tz at the move, 0.2 s after its command, not as the wrist rolls back.)
  s.base_bias = Eigen::Vector3d(0.2, 0, 0);  // tool down, yaw 0: reads (0.2, 0) N
  s.offset << -7.1 - 0.2, 2.4, 9.2 - gravity_z, -0.01, -1.5, 0.26;
  // The 9 cm pull raises Fx by ~3 N and Ty by ~1 N m (pull segments against 'move').
  s.height_gain << 33, 0, 0, 0, 11, 0;
  s.motion_gain << -20, 8, -10, -1.5, -4, 0.6;
  // The held cap reads more than its axial force and its torque (slopes of each channel within an
  // action, medians over robot/'s executions; robot_feb17/ in brackets):
  // - a push's lateral force goes with its axial force: within bottle64's 20 pushes (from the
  //   fingers' closing on), Fx by +1.09 N per N of Fz (0.34-1.77, all positive) and Fy by -0.83
  //   (-1.34 to -0.34, all negative) [11 pushes: +0.51, -0.53];
  s.axial_coupling << 1.09, -0.83;
  // - Fy goes with the wrist's wound-up torque: within the 67 twists of all three bottles by -2.48 N
  //   per N m of Tz (-3.11 to -1.79 between the quartiles, every one negative) [17 twists: -5.46],
  //   and it stays while the wind-up does: after bottle69's twists Fy returns with Tz at the move,
  //   0.2 s after its command, not when the fingers open. Fx's slope has no sign (32 of 67
  //   negative). Fz falls too (-0.57, 60 of 67 negative) but not with a wind-up the fingers no
  //   longer hold (bottle68's unpinch reads Fz at rest with Tz at 1.7 N m): a contact force, as the
  //   lid rising on its thread against the arm would make; not modelled;
  s.torque_coupling << 0, -2.48, 0;
  // - lateral forces read with the moment of a force 0.197 m down the tool axis: within the 20
  //   pushes Ty follows Fx and Tx follows -Fy by that lever (the least-squares lever of both, 0.16-
  //   0.24) [0.207]; the approach's disturbance shows it too (0.207 [0.244]), the twists less (0.057).
  s.contact_lever = 0.197;
  // The noise of the still arm, measured on both days' still segments (134: the gripper commands
  // from 1 s in, the move from 4 s in, once the wrist has turned). Within a segment it is white:
  // half the variance of sample-to-sample differences hardly grows from a lag of 10 ms to 1 s
  // (Fx 0.26 to 0.32 N on grasp_right), and its square root is, as a median over the segments:
  s.white_noise << 0.267, 0.168, 0.088, 0.047, 0.061, 0.018;
  // Between segments the level moves: the still tails of `move` (gripper open, no contact) spread
  // across executions by these (the pooled sd within bottle and day, 43 executions) ...
  s.bias << 1.47, 0.69, 0.31, 0.23, 0.33, 0.10;
  // ... and the level before a move (the still end of ungrasp_right, unpinch, neutral) and after
  // it (the move's still end: 3 rad of wrist roll in between) correlate by 0.64, the median of Fx..Ty
  // (0.55-0.73; Tz carries the released wind-up). The change comes as a step when the roll starts,
  // not over its travel: in both days' 43 moves the change from the level before, less its mean
  // per bottle and day, spreads Fx by 0.33 N over the first 0.1 s, 1.04 N at 0.4 s, 1.28 N at 1 s
  // and 1.36 N at the still end, and at 0.5 s it already correlates with the end's change by 0.85
  // (Fz 0.71, Tx 0.73, Ty 0.77), while the roll goes on to about 4.4 s.
  s.bias_start_correlation = 0.64;
  // While the arm moves the readings wander more: on the approach (41, both days, medians) half the
  // variance of differences 3 s apart exceeds the white part by these squared, and the excess at
  // 0.5 s is 0.42-0.60 of it (median 0.52), an AR(1)'s with a 0.7 s correlation time. (It holds
  // what motion_gain explains too, so it is an upper bound.)
  s.motion_noise << 1.13, 0.92, 0.77, 0.21, 0.29, 0.08;
  s.motion_noise_time = 0.7;
  // The closed reading during a twist varies across the executions of robot/*.csv by 0.5 and 0.6
  // units (bottle64, bottle69; 1.8 on bottle68, whose tabs make the cap out of round), at
  // 85 mm / 243 units = 0.35 mm a unit.
  s.gripper_spread = 0.55 * 0.085 / 243;
  // The reading changes every 0.11 s while the fingers close (266 of the 455 intervals between
  // changes in the 97 closures of both days; 407 within 0.10-0.12 s), and its first change comes
  // 0.08-0.30 s after the command (91 of the 97): a delay uniform over [0.08, 0.19] s plus the wait
  // for the next status (up to 0.11 s). That first status reads 1-4 units from the start in 89 of
  // the 97 closures (2 or 3 in 80), where a status at an arbitrary phase of the motion would read
  // 0-21: the fingers start in step with the status clock (the Robotiq driver sends a command only
  // in its polling loop, src/gripper_reading.h), 2.5 units, 0.013 s at 195 units/s, before it.
  s.gripper_period = 0.11;
  s.gripper_delay_min = 0.08;
  s.gripper_delay_max = 0.19;
  s.gripper_status_lead = 0.013;
  return w;
}

void switch_off_failure_modes(BottleWorld& w) {
  w.physics.pose_error = w.physics.tab_angle_range = 0;
  w.physics.friction_spread = w.physics.torque_spread = w.physics.grip_force_spread = 0;
  w.physics.threshold_spread = w.physics.stiffness_spread = 0;
  w.failure.handover = w.failure.cartesian_all_or_nothing = w.failure.early_return = false;
}

void validate_world(const BottleWorld& w) {
  auto positive = [](const BottleSpec& b, const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("bottle {}: {} must be positive, is {}", b.id(), field, v));
  };
  for (const auto& b : w.bottles) {
    positive(b, "cap_diameter", b.cap_diameter);
    positive(b, "cap_height", b.cap_height);
    positive(b, "lid_stiffness", b.lid_stiffness);
    positive(b, "release_angle", b.release_angle);
    positive(b, "friction", b.friction);
    if (b.cap_diameter >= 0.085) throw Error(fmt::format("bottle {}: cap_diameter {} m does not fit the gripper", b.id(), b.cap_diameter));
    if (b.lock == LockType::PushAndTwist) positive(b, "push_threshold", b.push_threshold);
    if (b.lock == LockType::PinchAndTwist) {
      positive(b, "pinch_threshold", b.pinch_threshold);
      positive(b, "unlock_angle", b.unlock_angle);
      positive(b, "tab_half_width", b.tab_half_width);
    }
  }
  if (!(w.physics.dt > 0)) throw Error("physics.dt must be positive");
  if (!(w.physics.arm_stiffness > 0)) throw Error("physics.arm_stiffness must be positive");
  if (!(w.failure.handover_failure >= 0 && w.failure.handover_failure <= 1))
    throw Error(fmt::format("failure.handover_failure must be a probability in [0, 1], is {}", w.failure.handover_failure));
  if (w.failure.handover_attempts < 1)
    throw Error(fmt::format("failure.handover_attempts must be at least 1, is {}", w.failure.handover_attempts));
  if (!(w.failure.handover_attempt_time >= 0))
    throw Error(fmt::format("failure.handover_attempt_time must not be negative, is {}", w.failure.handover_attempt_time));
  if (!(w.sensor.gripper_spread >= 0)) throw Error("sensor.gripper_spread must not be negative");
  if (!(w.sensor.bias_start_correlation >= 0 && w.sensor.bias_start_correlation <= 1))
    throw Error(fmt::format("sensor.bias_start_correlation must lie in [0, 1], is {}", w.sensor.bias_start_correlation));
  if (!(w.sensor.white_noise.minCoeff() >= 0) || !(w.sensor.bias.minCoeff() >= 0) || !(w.sensor.motion_noise.minCoeff() >= 0))
    throw Error("sensor.white_noise, sensor.bias and sensor.motion_noise must not be negative");
  if (!w.sensor.axial_coupling.allFinite() || !w.sensor.torque_coupling.allFinite())
    throw Error("sensor.axial_coupling and sensor.torque_coupling must be finite");
  if (!(std::abs(w.sensor.contact_lever) < 1))
    throw Error(fmt::format("sensor.contact_lever must lie within 1 m of the wrist, is {}", w.sensor.contact_lever));
  if (!(w.sensor.motion_noise_time > 0))
    throw Error(fmt::format("sensor.motion_noise_time must be positive, is {}", w.sensor.motion_noise_time));
  if (!(w.sensor.gripper_period >= 0)) throw Error(fmt::format("sensor.gripper_period must not be negative, is {}", w.sensor.gripper_period));
  if (!(w.sensor.gripper_status_lead >= 0 && w.sensor.gripper_status_lead <= w.sensor.gripper_period))
    throw Error(fmt::format("sensor.gripper_status_lead must lie in [0, gripper_period = {}], is {}", w.sensor.gripper_period,
                            w.sensor.gripper_status_lead));
  if (!(w.sensor.gripper_delay_min >= 0 && w.sensor.gripper_delay_max >= w.sensor.gripper_delay_min))
    throw Error(fmt::format("sensor.gripper_delay_min {} and _max {} must satisfy 0 <= min <= max", w.sensor.gripper_delay_min,
                            w.sensor.gripper_delay_max));
}

}  // namespace pipeline::baxter
