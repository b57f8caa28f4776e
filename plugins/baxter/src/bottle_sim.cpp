#include "bottle_sim.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::baxter {

namespace {

constexpr double kGravity = 9.81;
constexpr double kLidOffLift = 0.005;   // m of lift after which a free lid is off the thread
constexpr double kFingerReach = 0.004;  // m above the cap top the finger pads still hold
constexpr double kMinRoll = 1e-4;       // rad per step below which the wrist is not turning
// m of tool height over which sensor.height_gain was measured: the pull's 9 cm lift above the
// grasp (world_config). Beyond it the linearisation does not hold: on the approach from the
// natural pose, tens of cm above the cap, the recordings' Fx stays within its spread at the cap
// (-7.3 +- 1.9 N on bottle64's approaches against -7.3 at the cap, 'move'), where the linear term
// (33 N/m) kept growing: the simulated approach's Fx spread 3.9 N against the real 1.9. The term is
// held at the range's ends.
constexpr double kHeightGainRange = 0.090;

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

// What is left of a friction limit for one load once two others take their share (the loads
// on the fingers share one friction ellipse).
double remaining(double limit, double a, double b) { return std::sqrt(std::max(0.0, limit * limit - a * a - b * b)); }

double tool_roll(const Eigen::Isometry3d& tool) { return std::atan2(tool.linear()(1, 0), tool.linear()(0, 0)); }

}  // namespace

TrialPhysics TrialPhysics::draw(const BottleWorld& w, const BottleSpec& b, std::mt19937_64* rng) {
  TrialPhysics t;
  t.friction = b.friction;
  t.thread_torque = b.thread_torque;
  t.push_threshold = b.push_threshold;
  t.pinch_threshold = b.pinch_threshold;
  t.arm_stiffness = w.physics.arm_stiffness;
  if (!rng) return t;
  std::normal_distribution<double> n(0, 1);
  auto spread = [&](double mean, double relative) { return std::max(0.05 * mean, mean * (1 + relative * n(*rng))); };
  t.cap_error = Eigen::Vector3d(n(*rng), n(*rng), 0.5 * n(*rng)) * w.physics.pose_error;
  const double tabs = w.physics.tab_angle_range / 2;
  t.tab_offset = tabs > 0 ? std::uniform_real_distribution<double>(-tabs, tabs)(*rng) : 0.0;
  t.friction = spread(b.friction, w.physics.friction_spread);
  t.thread_torque = spread(b.thread_torque, w.physics.torque_spread);
  t.squeeze_factor = spread(1.0, w.physics.grip_force_spread);
  t.push_threshold = spread(b.push_threshold, w.physics.threshold_spread);
  t.pinch_threshold = spread(b.pinch_threshold, w.physics.threshold_spread);
  t.arm_stiffness = spread(w.physics.arm_stiffness, w.physics.stiffness_spread);
  if (w.failure.handover) {
    // The original's approach loop (notes section 4): grasp, ask the hand, retry up to the cap.
    std::bernoulli_distribution fails(w.failure.handover_failure);
    t.bottle_in_hand = false;
    for (int attempt = 0; attempt < w.failure.handover_attempts && !t.bottle_in_hand; ++attempt) {
      if (fails(*rng))
        ++t.handover_failures;
      else
        t.bottle_in_hand = true;
    }
  }
  return t;
}

SimulatedBottle::SimulatedBottle(const RobotPrimitives& robot, const BottleWorld& world, const std::string& bottle_id,
                                 const Joints& start, std::mt19937_64* rng)
    : robot_(robot), arm_(robot.arm), bottle_(world.bottle(bottle_id)), world_(world.physics), sensor_(world.sensor), failure_(world.failure),
      trial_(TrialPhysics::draw(world, bottle_, rng)), rng_(rng), q_(start), squeeze_command_(robot.gripper.force),
      opening_(robot.gripper.stroke), gripper_reading_(world.sensor, rng) {
  cap_top_ = world_.cap_position + trial_.cap_error;
  lid_top_ = cap_top_;
  const Eigen::Isometry3d tool = arm_.tool(q_);
  roll_ = tool_roll(tool);
  last_tool_ = tool.translation();
  lid_angle_ = 0;
  grasp_position_ = grasp_pose().translation();
  if (rng_) {  // start the sensor's bias in its stationary distribution
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 6; ++i) bias_[i] = sensor_.bias[i] * n(*rng_);
  }
}

Eigen::Vector2d SimulatedBottle::held_xy() const { return Eigen::Rotation2Dd(roll_ - grasp_roll_) * grasp_xy_; }

Eigen::Isometry3d SimulatedBottle::grasp_pose() const {
  // The perceived grasp: fingertip centre at the cap's mid height, tool pointing down, from the
  // nominal cap position (the robot does not know the trial's error).
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  g.linear() = Eigen::AngleAxisd(world_.grasp_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::Vector3d(1, -1, -1).asDiagonal();
  g.translation() = world_.cap_position - Eigen::Vector3d(0, 0, bottle_.cap_height / 2);
  return g;
}

void SimulatedBottle::event(const std::string& what) {
  events_.push_back(fmt::format("{:.2f} s: {}", time_, what));
}

void SimulatedBottle::hand_over(const std::string& label) {
  handed_over_ = true;
  if (trial_.handover_failures == 0) return;
  event(fmt::format("hand-over: the right hand's grasp of the bottle failed {} time(s){}", trial_.handover_failures,
                    trial_.bottle_in_hand ? "" : "; the approach goes on without a bottle in the hand"));
  const auto steps = static_cast<int>(std::lround(trial_.handover_failures * failure_.handover_attempt_time / world_.dt));
  for (int k = 0; k < steps; ++k) step(q_, command_closed_, 0, world_.dt, label);
}

void SimulatedBottle::run(const JointTrajectory& t) {
  if (t.samples() == 0) return;
  if (!handed_over_) hand_over(t.labels.front());  // the right hand takes the bottle before the left arm moves
  if (t.positions.cols() != 7) throw Error("trajectory: expected 7 joint columns");
  const Joints first = t.positions.row(0).transpose();
  if ((first - q_).cwiseAbs().maxCoeff() > 1e-3)
    throw Error(fmt::format("trajectory: starts {:.4f} rad away from the robot's current joints",
                            (first - q_).cwiseAbs().maxCoeff()));
  for (Eigen::Index k = 0; k < t.samples(); ++k) {
    const double dt = k == 0 ? world_.dt : t.time[k] - t.time[k - 1];
    const Joints q = t.positions.row(k).transpose();
    if (!arm_.within_limits(q, -1e-6)) throw Error(fmt::format("trajectory: sample {} is outside the joint limits", k));
    const double force = t.gripper_force.size() == t.samples() ? t.gripper_force[k] : 0.0;
    step(q, t.gripper[k] < 0.5 * robot_.gripper.stroke, force, dt, t.labels[static_cast<size_t>(k)]);
  }
}

void SimulatedBottle::step(const Joints& q, bool close, double force, double dt, const std::string& label) {
  time_ += dt;
  const double joint_travel = (q - q_).norm();  // rad
  // The joints break away from stiction: the sensor's bias steps (sense). A trajectory's holds
  // repeat their joints exactly, so a still arm travels 0.
  const bool joints_start = joint_travel > 0 && !joints_moving_;
  joints_moving_ = joint_travel > 0;
  q_ = q;
  const Eigen::Isometry3d tool = arm_.tool(q);
  const Eigen::Vector3d p = tool.translation() - cap_top_;
  const double speed = (tool.translation() - last_tool_).norm() / dt;
  last_tool_ = tool.translation();
  const double new_roll = tool_roll(tool);
  const double droll = wrap(new_roll - wrap(roll_));
  roll_ += droll;
  const double radius = bottle_.cap_diameter / 2;
  const double k_arm = trial_.arm_stiffness;
  if (close && force > 0) squeeze_command_ = force;
  const double squeeze = this->squeeze();
  const double grip_capacity = 2 * trial_.friction * squeeze;  // N, two finger contacts

  // Fingers: they act on a command late, when the gripper's driver sends it (gripper_reading).
  if (close != command_closed_) {
    command_closed_ = close;
    gripper_reading_.command(time_);
  }
  // The step moves the fingers when its middle is past their start (the start to the nearest step).
  if (command_closed_ != fingers_closing_ && gripper_reading_.acting(time_ - 0.5 * dt)) {
    fingers_closing_ = command_closed_;
    if (!fingers_closing_ && grasped_) {
      grasped_ = false;
      event(lid_off_ ? "released the lid" : "released the cap");
    }
    if (!fingers_closing_) closed_on_nothing_ = false;
  }
  const double travel = robot_.gripper.speed * dt;
  const double opening_before = opening_;
  if (!fingers_closing_) {
    opening_ = std::min(robot_.gripper.stroke, opening_ + travel);
  } else if (!grasped_) {
    const double next = std::max(0.0, opening_ - travel);
    const double contact = bottle_.cap_diameter - kPadCompression;
    if (!closed_on_nothing_ && opening_ > contact && next <= contact) {
      const double lateral = p.head<2>().norm();
      const bool in_band = p.z() <= kFingerReach && p.z() >= -bottle_.cap_height - kFingerReach;
      if (!trial_.bottle_in_hand) {
        closed_on_nothing_ = true;
        opening_ = next;
        event("closed the gripper on nothing: the right hand holds no bottle");
      } else if (in_band && !lid_off_ && lateral <= (robot_.gripper.stroke - bottle_.cap_diameter) / 2) {
        grasped_ = true;
        grasp_z_ = p.z();
        grasp_xy_ = p.head<2>();
        grasp_roll_ = roll_;
        // Where the pads stop varies from closure to closure (the cap is not perfectly round,
        // the pads land at another height): the real readings on a cap vary as much.
        if (rng_) {
          std::normal_distribution<double> n(0, 1);
          pad_stop_ = sensor_.gripper_spread * n(*rng_);
        }
        opening_ = contact + pad_stop_;
        held_torque_ = released_wrench_[5];  // a wind-up still held by stiction is now held by the cap
        event("fingers closed on the cap");
      } else {
        closed_on_nothing_ = true;
        opening_ = next;
        event(in_band ? "missed the cap" : "closed the gripper away from the cap");
      }
    } else if (grasped_) {
      opening_ = contact + pad_stop_;
    } else {
      opening_ = next;
    }
  }

  const bool fingers_moved = opening_ != opening_before;

  Eigen::Vector3d force_on_tool = Eigen::Vector3d::Zero();  // base frame
  axial_force_ = 0;
  if (grasped_) {
    // Axial: depth below where the fingers took hold (positive = pressing down).
    const double depth = grasp_z_ - p.z();
    double axial = 0;
    double squeezed = 0;  // N of `axial` that the fingers' squeeze on the chamfer makes, not the arm
    if (lid_off_) {
      axial = 0;
      held_torque_ = 0;  // a free lid turns with the fingers: the wind-up unwinds
    } else if (depth >= 0) {
      const double lid = bottle_.lock == LockType::PushAndTwist
                             ? std::min(bottle_.lid_travel, k_arm * depth / (k_arm + bottle_.lid_stiffness))
                             : 0.0;
      axial = k_arm * (depth - lid);
      // Fingers closing on the cap's chamfer press it down (and the tool up).
      squeezed = bottle_.taper * squeeze;
      axial += squeezed;
    } else if (released_) {
      lid_lift_ = -depth;
      axial = -bottle_.retention_force;
      if (lid_lift_ >= kLidOffLift && !lid_off_) {
        lid_off_ = true;
        event("lid off");
      }
    } else {
      axial = k_arm * depth;
    }
    const double axial_capacity = remaining(grip_capacity, held_torque_ / radius, 0);
    if (std::abs(axial) > axial_capacity) {
      // The fingers slide along the cap until friction carries the force.
      const double excess = (std::abs(axial) - axial_capacity) / k_arm;
      grasp_z_ += axial > 0 ? -excess : excess;
      axial = std::copysign(axial_capacity, axial);
      if (grasp_z_ > kFingerReach) {
        grasped_ = false;
        closed_on_nothing_ = true;
        held_torque_ = 0;
        event("the fingers slid off the cap");
      }
    }
    axial_force_ = axial;
    arm_axial_ = axial - squeezed;
    // Lateral: the compliant arm pulls on the held cap. A wrist roll about a tool axis off the
    // cap's axis carries the held point round it (by 2 sin(roll / 2) times the offset), so a twist
    // loads the cap sideways as much as the approach missed its axis.
    Eigen::Vector2d lateral = k_arm * (p.head<2>() - held_xy());
    const double lateral_capacity = remaining(grip_capacity, axial, held_torque_ / radius);
    if (lateral.norm() > lateral_capacity) {
      const Eigen::Vector2d held = p.head<2>() - lateral.normalized() * lateral_capacity / k_arm;
      grasp_xy_ = Eigen::Rotation2Dd(grasp_roll_ - roll_) * held;
      lateral = lateral.normalized() * lateral_capacity;
      if ((p.head<2>() - held).norm() > radius && grasped_) {
        grasped_ = false;
        closed_on_nothing_ = true;
        event("a sideways move pulled the fingers off the cap");
      }
    }
    force_on_tool = Eigen::Vector3d(-lateral.x(), -lateral.y(), axial);
    // A push lid no longer pressed disengages its inner cap: the outer shell can only hold the
    // ratchet's torque.
    if (bottle_.lock == LockType::PushAndTwist && axial < trial_.push_threshold &&
        std::abs(held_torque_) > world_.ratchet_torque)
      held_torque_ = std::copysign(world_.ratchet_torque, held_torque_);

    // Rotation about the cap axis (+ = counter-clockwise from above = unscrewing).
    if (grasped_ && !lid_off_ && std::abs(droll) > kMinRoll) {
      const double capacity = remaining(grip_capacity, axial, lateral.norm()) * radius;  // N m
      bool thread_free = true;
      bool ratchet = false;
      if (bottle_.lock == LockType::PushAndTwist) {
        thread_free = axial >= trial_.push_threshold;
        ratchet = !thread_free;
      } else if (bottle_.lock == LockType::PinchAndTwist) {
        // Until the lugs clear, only a squeeze on the tabs frees the thread; a grip elsewhere or
        // a weaker one slips round the locked lid.
        const double misalignment = std::abs(std::remainder(roll_ - (lid_angle_ + trial_.tab_offset), M_PI));
        thread_free = unscrewed_ >= bottle_.unlock_angle ||
                      (misalignment <= bottle_.tab_half_width && squeeze >= trial_.pinch_threshold);
      }
      double needed = trial_.thread_torque;
      const bool tight = droll < 0 && unscrewed_ <= 0;
      if (tight) {
        // Turning a closed lid tighter: the thread resists with what it takes to turn it, which
        // the grip holds up to its capacity (no slip event: the wrist barely moved).
        held_torque_ = std::copysign(std::min(needed, capacity), droll);
      } else if (ratchet) {
        lid_angle_ += droll;  // the outer shell turns, the inner cap does not
        held_torque_ = std::copysign(world_.ratchet_torque, droll);
        if (slipping_) slipping_ = false;
      } else if (thread_free && needed <= capacity) {
        lid_angle_ += droll;
        unscrewed_ = std::max(0.0, unscrewed_ + droll);
        held_torque_ = std::copysign(needed, droll);
        slipping_ = false;
        if (!released_ && unscrewed_ >= bottle_.release_angle) {
          released_ = true;
          event("thread released");
        }
      } else {
        held_torque_ = std::copysign(capacity, droll);
        if (!slipping_) event(thread_free ? "grip slip: the thread torque exceeds the grip" : "grip slip: the lid is locked");
        slipping_ = true;
      }
    }
  }
  Eigen::Matrix<double, 6, 1> contact;
  if (grasped_) {
    contact.head<3>() = tool.linear().transpose() * force_on_tool;
    contact.tail<3>() = Eigen::Vector3d(0, 0, held_torque_);  // about the tool axis
    // What the arm keeps when the fingers open: the recordings keep Fz and Tz through ungrasp and
    // neutral, but Fx and Fy step back within 0.2 s of the fingers opening (bottle69 ungrasp_right:
    // by up to 8 N after a twist).
    released_wrench_.setZero();
    released_wrench_[2] = contact[2];
    released_wrench_[5] = contact[5];
    read_contact(contact, (tool.linear().transpose() * Eigen::Vector3d(0, 0, arm_axial_)).z());
  } else {
    // The arm's series-elastic deflection stays, held by joint stiction, after the fingers let
    // go, until the arm moves again (the recordings keep Fz and Tz through ungrasp and neutral
    // until the next motion).
    if (speed > 1e-3 || std::abs(droll) > kMinRoll) released_wrench_.setZero();
    held_torque_ = 0;
    contact = released_wrench_;
    read_contact(contact, 0);
  }

  SensorSample s;
  s.time = time_;
  s.wrench = sense(tool, speed + 0.01 * std::abs(droll) / dt, joints_start, joint_travel > 0 || fingers_moved, dt, contact);
  const auto& g = robot_.gripper;
  s.gripper = gripper_reading_.sample(
      time_, std::round(g.reading_open + (g.reading_closed - g.reading_open) * (1 - opening_ / g.stroke)));
  s.label = label;
  log_.push_back(std::move(s));
  // A lid still on the thread rises as it is pulled; a lid off in the fingers moves with them.
  if (!lid_off_) lid_top_ = cap_top_ + Eigen::Vector3d(0, 0, lid_lift_);
  else if (grasped_) lid_top_ = tool.translation() - Eigen::Vector3d(held_xy().x(), held_xy().y(), grasp_z_);
  states_.push_back({q_, opening_, lid_top_, lid_angle_});
}

void SimulatedBottle::read_contact(Eigen::Matrix<double, 6, 1>& contact, double arm_axial) const {
  // What the wrist reads with the wrench the arm holds beyond its axial force and torque
  // (world_config: each measured within the recordings' contact actions): a lateral force with the
  // axial force the arm presses or lifts the cap with, and a force with the wrist's wound-up
  // torque, which stays while joint stiction holds the wind-up after the fingers open (bottle69's
  // Fy returns with Tz at the move, not at the release). They go into the reading only: the
  // lateral force is a few N against a grip of over 100 N.
  // A lateral force at the fingers, `contact_lever` down the tool axis from where the wrench is
  // referred, reads with its moment: r x F for r = (0, 0, lever). The force that comes with the
  // wind-up does not (within the twists Tx and Ty follow Fx and Fy by 0.06 m, not 0.2): it is
  // the estimate's, not a force at the fingers.
  Eigen::Vector2d lateral = contact.head<2>() + sensor_.axial_coupling * arm_axial;
  contact[3] -= sensor_.contact_lever * lateral.y();
  contact[4] += sensor_.contact_lever * lateral.x();
  contact.head<2>() = lateral;
  contact.head<3>() += sensor_.torque_coupling * contact[5];
}

Eigen::Matrix<double, 6, 1> SimulatedBottle::sense(const Eigen::Isometry3d& tool, double speed, bool joints_start, bool moving, double dt,
                                                   const Eigen::Matrix<double, 6, 1>& contact) {
  Eigen::Matrix<double, 6, 1> r = sensor_.offset + contact;
  // Gravity compensation with a wrong payload: the residual weight seen in the tool frame.
  const Eigen::Vector3d weight = tool.linear().transpose() * Eigen::Vector3d(0, 0, -sensor_.payload_error * kGravity);
  r.head<3>() += weight;
  r.tail<3>() += sensor_.payload_lever.cross(weight);
  // A force error fixed in the base frame turns with the wrist in the tool frame, and the
  // gravity-model error changes with the arm's configuration, linearised in the tool height
  // about the grasp pose over the range it was measured on.
  r.head<3>() += tool.linear().transpose() * sensor_.base_bias;
  r += sensor_.height_gain * std::clamp(tool.translation().z() - grasp_position_.z(), -kHeightGainRange, kHeightGainRange);
  // Unmodelled joint friction while moving appears in the wrench estimate.
  r += sensor_.motion_gain * std::min(speed, 1.0);
  if (rng_) {
    // Joint stiction holds the estimate's bias while the arm is still; it steps when the joints
    // break away and then holds while they move (the recordings' moves change level within 0.5 s
    // of a 4 s roll: world_config), an AR(1) over the motions' starts. A moving arm or moving
    // fingers add a disturbance of their own (an AR(1) in time) that dies away once they stop (the
    // gripper's actions spread beyond the white noise as much as the approach: ungrasp_right and
    // unpinch 0.6-0.9 N Fx at lags of 0.5-3 s), and every sample has white noise.
    std::normal_distribution<double> n(0, 1);
    const double rho = sensor_.bias_start_correlation, innovation = std::sqrt(1 - rho * rho);
    const double rho_m = std::exp(-dt / sensor_.motion_noise_time), innovation_m = std::sqrt(1 - rho_m * rho_m);
    for (int i = 0; i < 6; ++i) {
      motion_noise_[i] *= rho_m;
      if (joints_start) bias_[i] = rho * bias_[i] + innovation * sensor_.bias[i] * n(*rng_);
      if (moving) motion_noise_[i] += innovation_m * sensor_.motion_noise[i] * n(*rng_);
      r[i] += bias_[i] + motion_noise_[i] + sensor_.white_noise[i] * n(*rng_);
    }
  }
  return r;
}

Eigen::VectorXd SimulatedBottle::observation() const {
  Eigen::VectorXd o = Eigen::VectorXd::Zero(7);
  if (log_.empty()) return o;
  o.head<6>() = log_.back().wrench;
  o[6] = log_.back().gripper;
  return o;
}

}  // namespace pipeline::baxter
