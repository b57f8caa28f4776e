#include "trajectory_builder.h"

#include "ik.h"
#include "primitives.h"
#include "spline.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::baxter {

namespace {
constexpr double kPregraspHeight = 0.07;  // m above the cap, as the original cap planner
constexpr double kPregraspSettle = 0.2;  // s between the two motions of the approach
constexpr int kWrist = 6;                 // w2, the roll joint about the tool axis
constexpr double kSelfMotionStep = 0.02;   // rad, max joint change between self-motion via points
}  // namespace

TrajectoryBuilder::TrajectoryBuilder(const RobotPrimitives& robot, const Eigen::Isometry3d& grasp_pose, ArmState start,
                                     double dt, double velocity_scaling, double acceleration_limit)
    : robot_(robot), arm_(robot.arm), grasp_pose_(grasp_pose), state_(start), dt_(dt), scaling_(velocity_scaling),
      acceleration_limit_(acceleration_limit), initial_closed_(start.closed) {
  if (!arm_.within_limits(start.q, -1e-9)) throw Error("trajectory: the start pose is outside the joint limits");
  if (start.in_flight.rows() > 0) {
    // The arm is still moving from the last action: it finishes that motion first.
    if (start.in_flight.cols() != 7) throw Error("trajectory: the motion in flight must have 7 joint columns");
    in_flight_ = start.in_flight;
    now_ = static_cast<double>(in_flight_.rows() - 1) * dt_;
    state_.q = in_flight_.bottomRows(1).transpose();
  }
  pieces_.push_back({{now_}, {state_.q}, false, ""});
}

double TrajectoryBuilder::duration() const { return std::max(now_, command_); }

void TrajectoryBuilder::synchronise() { command_ = std::max(command_, now_); }

double TrajectoryBuilder::segment_time(const Joints& a, const Joints& b) const {
  const Joints v = Joints(robot_.arm.velocity_limits) * scaling_;
  // A clamped cubic reaches 1.5x its mean speed; keep that under the limit.
  const double t = 1.5 * ((b - a).cwiseAbs().cwiseQuotient(v)).maxCoeff();
  return std::max(t, dt_);
}

void TrajectoryBuilder::hold(double seconds, const std::string& label) {
  if (seconds <= 0) return;
  command_ += seconds;
  if (command_ <= now_) return;  // early return: the sleep passes while the arm still moves
  now_ = command_;
  pieces_.push_back({{now_}, {state_.q}, false, label});
}

void TrajectoryBuilder::motion(const std::vector<Joints>& via, const std::string& label) {
  if (via.empty()) return;
  if (command_ > now_) {  // sent after the arm came to rest: it waits still until then
    now_ = command_;
    pieces_.push_back({{now_}, {state_.q}, false, label});
  }
  // A motion sent while the arm still moves starts where that one ends (the original's
  // controller would replace the goal; at Baxter's speeds the motions end within their sleeps).
  Piece p{{}, {}, true, label};
  Joints last = state_.q;
  for (const Joints& q : via) {
    if ((q - last).cwiseAbs().maxCoeff() < 1e-9) continue;
    now_ += segment_time(last, q);
    p.times.push_back(now_);
    p.via.push_back(q);
    last = q;
  }
  if (p.via.empty()) return;
  // Keep the piece's peak joint acceleration under the limit: time scaling by k divides
  // accelerations by k^2 (capped: a piece never needs more than a few stretches).
  const double t0 = pieces_.back().times.back();
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::vector<double> t{t0};
    Eigen::MatrixXd points(static_cast<Eigen::Index>(p.via.size() + 1), 7);
    points.row(0) = state_.q.transpose();
    for (size_t k = 0; k < p.via.size(); ++k) {
      t.push_back(p.times[k]);
      points.row(static_cast<Eigen::Index>(k + 1)) = p.via[k].transpose();
    }
    const CubicSpline spline(t, points);
    double peak = 0;
    const int samples = 20 * static_cast<int>(t.size());
    for (int k = 0; k <= samples; ++k)
      peak = std::max(peak, spline.acceleration(t0 + (t.back() - t0) * k / samples).cwiseAbs().maxCoeff());
    if (peak <= acceleration_limit_) break;
    const double stretch = std::sqrt(peak / acceleration_limit_) * 1.05;
    for (double& time : p.times) time = t0 + (time - t0) * stretch;
  }
  now_ = p.times.back();
  state_.q = last;
  pieces_.push_back(std::move(p));
  if (!modes_.early_return) synchronise();
}

void TrajectoryBuilder::command_gripper(bool close, double settle, const std::string& label, double force) {
  if (close) close_force_ = force;
  gripper_.push_back({command_, close, close_force_});
  state_.closed = close;
  hold(std::max(settle, dt_), label);
}

void TrajectoryBuilder::rotate_wrist_to(double target, double settle, const std::string& label) {
  const double lo = robot_.arm.lower[kWrist], hi = robot_.arm.upper[kWrist];
  if (target < lo || target > hi)
    throw Error(fmt::format("{}: wrist roll target {:.3f} rad is outside the joint limits [{}, {}]", label, target, lo, hi));
  Joints q = state_.q;
  q[kWrist] = target;
  motion({q}, label);
  hold(settle, label);
}

void TrajectoryBuilder::return_to_natural(const std::string& label) {
  // Mirroring paper, 3.3: at a joint limit the arm first returns to its natural pose. Only the
  // roll joint returns (the tool stays where it is); a closed gripper is opened first and closed
  // again after, so that the return does not turn the lid back.
  events_.push_back(fmt::format("joint limit of {}: return to the natural pose", robot_.arm.joint_names[kWrist]));
  synchronise();
  const bool was_closed = state_.closed;
  const double gripper_time = gripper_command_seconds(robot_.gripper);
  if (was_closed) command_gripper(false, gripper_time, label, 0);
  Joints q = state_.q;
  q[kWrist] = robot_.arm.natural_pose[kWrist];
  motion({q}, label);
  synchronise();
  if (was_closed) command_gripper(true, gripper_time, label, close_force_);
}

bool TrajectoryBuilder::reconfigure_towards_natural(int joint, const std::string& label) {
  // The tool pose is kept, so unlike the wrist-roll return the grip is not released: nothing the
  // fingers hold is moved. Via points are IK projections of the joint-space line to the target
  // configuration back onto the tool pose, close enough that the spline between them stays on it.
  const Eigen::Isometry3d pose = arm_.tool(state_.q);
  IkOptions o;
  o.restarts = 0;  // the configuration reached from the natural pose itself, not another branch
  const IkResult goal = solve_ik(arm_, pose, arm_.natural_pose(), o);
  if (!goal.converged) return false;
  const Joints from = state_.q;
  const double span = (goal.q - from).cwiseAbs().maxCoeff();
  if (span < 1e-3) return false;  // already there: the limit is not a matter of configuration
  const int n = static_cast<int>(std::ceil(span / kSelfMotionStep));
  std::vector<Joints> via;
  Joints last = from;
  for (int k = 1; k <= n; ++k) {
    const Joints guess = from + (goal.q - from) * (static_cast<double>(k) / n);
    const IkResult r = solve_ik(arm_, pose, guess, o);
    if (!r.converged || (r.q - last).cwiseAbs().maxCoeff() > 2 * kSelfMotionStep) return false;
    via.push_back(r.q);
    last = r.q;
  }
  events_.push_back(fmt::format("joint limit of {}: return to the natural pose", robot_.arm.joint_names[static_cast<size_t>(joint)]));
  synchronise();
  motion(via, label);
  synchronise();
  return true;
}

std::vector<Joints> TrajectoryBuilder::cartesian(const Eigen::Isometry3d& target, const std::string& what,
                                                 const std::string& label, bool reconfigure) {
  try {
    try {
      return cartesian_path(arm_, state_.q, target, what);
    } catch (const Unreachable& e) {
      // Mirroring 3.3 for any joint: at a joint limit, back to the natural pose, then on. One
      // retry: a second refusal is the target's, not the configuration's.
      if (!reconfigure || e.joint() < 0 || !reconfigure_towards_natural(e.joint(), label)) throw;
      return cartesian_path(arm_, state_.q, target, what);
    }
  } catch (const Unreachable& e) {
    // The original accepted a path only at fraction 1.0 and otherwise moved nothing (its retries
    // recompute the same path from the same state: our solver is deterministic, so they would too).
    if (!modes_.cartesian_all_or_nothing) throw;
    refused_.push_back(e.what());
    return {};
  }
}

void TrajectoryBuilder::add(const std::string& name, const std::string& where) {
  const Primitive* p = robot_.find(name);
  if (!p) {
    std::string known;
    for (const auto& x : robot_.primitives) known += x.name + " ";
    for (const auto& x : robot_.actions) known += x.name + " ";
    throw Error(fmt::format("{}: unknown primitive or action '{}' (known: {})", where, name, known));
  }
  add(*p, name);
}

void TrajectoryBuilder::add(const Primitive& p, const std::string& label) {
  for (const MotionStep& s : p.steps) {
    switch (s.kind) {
      case MotionStep::Kind::Gripper:
        command_gripper(s.close, s.seconds, label, s.force > 0 ? s.force : robot_.gripper.force);
        break;
      case MotionStep::Kind::Wait:
        hold(s.seconds, label);
        break;
      case MotionStep::Kind::WristTo:
        rotate_wrist_to(s.angle, s.seconds, label);
        break;
      case MotionStep::Kind::Rotate: {
        // The tool axis is the w2 axis, so a rotation about the tool is a w2 increment; with the
        // tool pointing down, +angle (counter-clockwise seen from above) is a negative w2 turn.
        const double lo = robot_.arm.lower[kWrist], hi = robot_.arm.upper[kWrist];
        const double target = state_.q[kWrist] - s.angle;
        if (target < lo || target > hi) return_to_natural(label);
        rotate_wrist_to(state_.q[kWrist] - s.angle, s.seconds, label);
        break;
      }
      case MotionStep::Kind::Translate: {
        Eigen::Isometry3d target = arm_.tool(state_.q);
        const double z = target.translation().z(), z0 = grasp_pose_.translation().z();
        target.translation() += s.translation;
        // A closed gripper below the grasp height is pressing on the cap, which has given all it
        // will: pressing again holds the press (one step deep) instead of driving the fingers
        // down along the cap.
        if (state_.closed && z < z0 && s.translation.z() < 0)
          target.translation().z() = std::min(z, std::max(target.translation().z(), z0 + s.translation.z()));
        const std::string what = fmt::format("{} (translate)", label);
        const std::vector<Joints> path = cartesian(target, what, label, true);
        if (path.empty()) {  // nothing moved
          hold(s.seconds, label);
          break;
        }
        std::vector<Joints> via;
        for (size_t i = 9; i < path.size(); i += 10) via.push_back(path[i]);
        if (via.empty() || (via.back() - path.back()).norm() > 0) via.push_back(path.back());
        motion(via, label);
        hold(s.seconds, label);
        break;
      }
      case MotionStep::Kind::ApproachCap: {
        Eigen::Isometry3d above = grasp_pose_;
        above.translation().z() += kPregraspHeight;
        IkOptions options;
        options.max_iterations = 1000;
        IkResult r = solve_ik(arm_, above, robot_.arm.natural_pose, options);
        if (!r.converged)
          throw Unreachable(fmt::format("{}: the pre-grasp pose ({:.3f}, {:.3f}, {:.3f}) m above the cap is unreachable "
                                  "(misses by {:.1f} mm)",
                                  label, above.translation().x(), above.translation().y(), above.translation().z(),
                                  r.position_error * 1e3));
        motion({r.q}, label);
        hold(kPregraspSettle, label);  // joint-space move and Cartesian descent are two plans
        const auto path = cartesian(grasp_pose_, fmt::format("{} (descend onto the cap)", label), label, false);
        if (path.empty()) {  // the gripper stays above the cap
          hold(s.seconds, label);
          break;
        }
        std::vector<Joints> via;
        for (size_t i = 9; i < path.size(); i += 10) via.push_back(path[i]);
        via.push_back(path.back());
        motion(via, label);
        hold(s.seconds, label);
        break;
      }
    }
  }
}

void TrajectoryBuilder::wait(double seconds, const std::string& label) { hold(seconds, label); }

void TrajectoryBuilder::move_to(const Joints& q, const std::string& label) {
  if (!arm_.within_limits(q)) throw Error(fmt::format("{}: joint target outside the limits", label));
  motion({q}, label);
  synchronise();
}

void TrajectoryBuilder::follow(const std::vector<Eigen::Isometry3d>& poses, const std::vector<double>& times,
                               const std::vector<bool>& closed, const std::string& label, const std::string& where) {
  if (poses.size() != times.size() || poses.size() != closed.size()) throw Error(where + ": poses, times and grip differ in length");
  synchronise();
  Piece p{{}, {}, true, label};
  const double t0 = now_;
  Joints q = state_.q;
  for (size_t i = 0; i < poses.size(); ++i) {
    IkResult r = solve_ik(arm_, poses[i], q);
    if (!r.converged)
      throw Unreachable(fmt::format("{}: target pose {} ({:.3f}, {:.3f}, {:.3f}) m is unreachable (misses by {:.1f} mm)", where, i,
                              poses[i].translation().x(), poses[i].translation().y(), poses[i].translation().z(),
                              r.position_error * 1e3));
    q = r.q;
    const double t = t0 + std::max(times[i] - times[0], 0.0) + dt_;
    const double earliest = (p.times.empty() ? now_ : p.times.back()) + segment_time(p.via.empty() ? state_.q : p.via.back(), q);
    p.times.push_back(std::max(t, earliest));
    p.via.push_back(q);
    if (closed[i] != state_.closed) {
      gripper_.push_back({p.times.back(), closed[i], robot_.gripper.force});
      state_.closed = closed[i];
    }
  }
  if (p.via.empty()) return;
  now_ = p.times.back();
  state_.q = p.via.back();
  pieces_.push_back(std::move(p));
  synchronise();
}

JointTrajectory TrajectoryBuilder::build() const {
  // Group consecutive moving pieces into spline blocks that start from the preceding still pose.
  std::vector<std::pair<double, double>> block_range;
  std::vector<CubicSpline> splines;
  std::vector<std::pair<double, std::string>> labels;  // (end time of piece, label)
  for (size_t i = 1; i < pieces_.size();) {
    if (!pieces_[i].moving) {
      labels.push_back({pieces_[i].times.back(), pieces_[i].label});
      ++i;
      continue;
    }
    std::vector<double> t{pieces_[i - 1].times.back()};
    std::vector<Joints> via{pieces_[i - 1].via.back()};
    while (i < pieces_.size() && pieces_[i].moving) {
      for (size_t k = 0; k < pieces_[i].times.size(); ++k) {
        t.push_back(pieces_[i].times[k]);
        via.push_back(pieces_[i].via[k]);
      }
      labels.push_back({pieces_[i].times.back(), pieces_[i].label});
      ++i;
    }
    Eigen::MatrixXd points(static_cast<Eigen::Index>(via.size()), 7);
    for (size_t k = 0; k < via.size(); ++k) points.row(static_cast<Eigen::Index>(k)) = via[k].transpose();
    splines.emplace_back(t, points);
    block_range.push_back({t.front(), t.back()});
  }
  JointTrajectory out;
  out.joint_names = robot_.arm.joint_names;
  const auto n = static_cast<Eigen::Index>(std::ceil(duration() / dt_ - 1e-9)) + 1;
  out.time.resize(n);
  out.positions.resize(n, 7);
  out.gripper.resize(n);
  out.gripper_force.resize(n);
  out.labels.resize(static_cast<size_t>(n));
  size_t block = 0, label = 0, grip = 0;
  bool closed = initial_closed_;
  double force = 0;  // no command yet: the gripper keeps its squeeze
  Joints still = pieces_.front().via.front();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt_;
    out.time[k] = t;
    while (block < splines.size() && t > block_range[block].second) {
      still = splines[block].position(block_range[block].second);
      ++block;
    }
    if (k < in_flight_.rows())
      out.positions.row(k) = in_flight_.row(k);
    else if (block < splines.size() && t >= block_range[block].first)
      out.positions.row(k) = splines[block].position(t).transpose();
    else
      out.positions.row(k) = still.transpose();
    // Every via point is within the limits, but the spline through them can overshoot a limit
    // between two of them; the joint controller clamps the command, as here.
    out.positions.row(k) = out.positions.row(k).cwiseMax(robot_.arm.lower.transpose()).cwiseMin(robot_.arm.upper.transpose());
    for (; grip < gripper_.size() && gripper_[grip].time <= t + 1e-12; ++grip) {
      closed = gripper_[grip].close;
      force = gripper_[grip].force;
    }
    out.gripper[k] = closed ? 0.0 : robot_.gripper.stroke;
    out.gripper_force[k] = force;
    while (label + 1 < labels.size() && t > labels[label].first + 1e-12) ++label;
    out.labels[static_cast<size_t>(k)] = labels.empty() ? "" : labels[label].second;
  }
  return out;
}

}  // namespace pipeline::baxter
