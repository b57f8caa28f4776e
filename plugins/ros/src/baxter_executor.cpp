#include "baxter_executor.h"

#include "ros_node.h"

#include <pipe/error.h>

#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndpointState.h>
#include <baxter_core_msgs/JointCommand.h>
#include <geometry_msgs/WrenchStamped.h>
#include <ros/callback_queue.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

namespace pipeline::rosbridge {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Polls `ready` every 5 ms for up to `timeout` seconds.
template <class F>
bool wait_for(F&& ready, double timeout) {
  const auto start = Clock::now();
  while (!ready()) {
    if (seconds_since(start) > timeout) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

BaxterRosOptions BaxterRosOptions::resolved() const {
  if (side != "left" && side != "right") throw Error(fmt::format("side '{}': Baxter's arms are 'left' and 'right'", side));
  BaxterRosOptions o = *this;
  if (o.joint_command.empty()) o.joint_command = "/robot/limb/" + side + "/joint_command";
  if (o.wrench.empty()) o.wrench = "/robot/limb/" + side + "/endpoint_state";
  if (o.gripper_command.empty()) o.gripper_command = "/robot/end_effector/" + side + "_gripper/command";
  if (o.gripper_joint.empty()) o.gripper_joint = side + "_gripper";
  if (!(o.connect_timeout > 0) || !(o.state_timeout > 0)) throw Error("connect_timeout and state_timeout must be positive");
  return o;
}

BaxterRosBackend::BaxterRosBackend(BaxterRosOptions options) : o_(options.resolved()) {
  master_ = connect_to_master(o_.master_uri, o_.connect_timeout);
}

std::string BaxterRosBackend::describe() const {
  return fmt::format("the {} arm of a Baxter over ROS (master {}, commands on {})", o_.side, master_, o_.joint_command);
}

std::unique_ptr<Executor> BaxterRosBackend::start_trial(const ExecutionRequest& request) const {
  return std::make_unique<BaxterRosExecutor>(o_, request);
}

// What the callbacks write and the executor reads.
struct BaxterRosExecutor::State {
  std::mutex mutex;
  bool have_joints = false, have_wrench = false, have_gripper = false;
  ArmJoints joints = ArmJoints::Zero();
  Clock::time_point joints_at;
  Wrench wrench = Wrench::Zero();
  double gripper = 0;
  bool task_complete = false;
};

BaxterRosExecutor::BaxterRosExecutor(const BaxterRosOptions& options, const ExecutionRequest& request)
    : o_(options), request_(request), state_(std::make_shared<State>()) {
  if (!request.robot || !request.world) throw Error("ros.baxter: the trial gives no robot or world");
  for (const auto& j : request.robot->arm.joint_names) names_.push_back(j.rfind(o_.side + "_", 0) == 0 ? j : o_.side + "_" + j);
  if (names_.size() != 7) throw Error(fmt::format("ros.baxter: the arm has {} joints, Baxter's have 7", names_.size()));
  // The grasp is where the world configuration puts the cap, as the original took it from its
  // fixed configuration: fingertip centre at the cap's mid height, tool pointing down.
  const BottleSpec& bottle = request.world->bottle(request.bottle);
  const WorldPhysics& w = request.world->physics;
  grasp_ = Eigen::Isometry3d::Identity();
  grasp_.linear() = Eigen::AngleAxisd(w.grasp_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                    Eigen::Vector3d(1, -1, -1).asDiagonal();
  grasp_.translation() = w.cap_position - Eigen::Vector3d(0, 0, bottle.cap_height / 2);

  queue_ = std::make_unique<ros::CallbackQueue>();
  node_ = std::make_unique<ros::NodeHandle>();
  node_->setCallbackQueue(queue_.get());
  joint_pub_ = node_->advertise<baxter_core_msgs::JointCommand>(o_.joint_command, 100);
  gripper_pub_ = node_->advertise<baxter_core_msgs::EndEffectorCommand>(o_.gripper_command, 10);

  std::shared_ptr<State> s = state_;
  const std::vector<std::string> names = names_;
  const std::string gripper_joint = o_.gripper_joint;
  subs_.push_back(node_->subscribe<sensor_msgs::JointState>(
      o_.joint_states, 100, [s, names, gripper_joint](const sensor_msgs::JointState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(s->mutex);
        ArmJoints q;
        int found = 0;
        for (size_t i = 0; i < m->name.size() && i < m->position.size(); ++i) {
          if (m->name[i] == gripper_joint) s->gripper = m->position[i], s->have_gripper = true;
          for (size_t j = 0; j < names.size(); ++j)
            if (m->name[i] == names[j]) q(static_cast<Eigen::Index>(j)) = m->position[i], ++found;
        }
        if (found == 7) s->joints = q, s->have_joints = true, s->joints_at = Clock::now();
      }));
  auto on_wrench = [s](const geometry_msgs::Wrench& w) {
    std::lock_guard<std::mutex> lock(s->mutex);
    s->wrench << w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z;
    s->have_wrench = true;
  };
  if (o_.wrench_type == WrenchType::EndpointState)
    subs_.push_back(node_->subscribe<baxter_core_msgs::EndpointState>(
        o_.wrench, 100, [on_wrench](const baxter_core_msgs::EndpointState::ConstPtr& m) { on_wrench(m->wrench); }));
  else
    subs_.push_back(node_->subscribe<geometry_msgs::WrenchStamped>(
        o_.wrench, 100, [on_wrench](const geometry_msgs::WrenchStamped::ConstPtr& m) { on_wrench(m->wrench); }));
  if (!o_.task_complete.empty())
    subs_.push_back(node_->subscribe<std_msgs::Bool>(o_.task_complete, 10, [s](const std_msgs::Bool::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(s->mutex);
      s->task_complete = m->data;
    }));
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, queue_.get());
  spinner_->start();

  const double timeout = o_.connect_timeout;
  if (!wait_for([&] { return joint_pub_.getNumSubscribers() > 0; }, timeout))
    throw Error(fmt::format("ros.baxter: nothing subscribes to {} within {} s (is the robot enabled?)", o_.joint_command, timeout));
  if (!wait_for([&] { return gripper_pub_.getNumSubscribers() > 0; }, timeout))
    throw Error(fmt::format("ros.baxter: nothing subscribes to {} within {} s", o_.gripper_command, timeout));
  auto heard = [&](bool State::*flag) {
    return wait_for([&] {
      std::lock_guard<std::mutex> lock(s->mutex);
      return (*s).*flag;
    }, timeout);
  };
  if (!heard(&State::have_joints))
    throw Error(fmt::format("ros.baxter: no joint states of {} .. {} on {} within {} s", names_.front(), names_.back(),
                            o_.joint_states, timeout));
  if (!heard(&State::have_wrench))
    throw Error(fmt::format("ros.baxter: no {} on {} within {} s", wrench_type_name(o_.wrench_type), o_.wrench, timeout));
  {
    std::lock_guard<std::mutex> lock(s->mutex);
    if (s->have_gripper) command_closed_ = s->gripper > 0.5 * (request.robot->gripper.reading_open + request.robot->gripper.reading_closed);
  }
}

BaxterRosExecutor::~BaxterRosExecutor() {
  if (spinner_) spinner_->stop();
}

ArmJoints BaxterRosExecutor::joints() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->joints;
}

bool BaxterRosExecutor::task_complete() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->task_complete;
}

double BaxterRosExecutor::gripper_reading_now() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (state_->have_gripper) return state_->gripper;
  // No reading on the joint states: the commanded end.
  const GripperDescription& g = request_.robot->gripper;
  return command_closed_ ? g.reading_closed : g.reading_open;
}

Eigen::VectorXd BaxterRosExecutor::observation() const {
  Eigen::VectorXd o(7);
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    o.head<6>() = state_->wrench;
  }
  o(6) = gripper_reading_now();
  return o;
}

void BaxterRosExecutor::stop_arm() {
  baxter_core_msgs::JointCommand stop;
  stop.mode = baxter_core_msgs::JointCommand::VELOCITY_MODE;
  stop.names = names_;
  stop.command.assign(names_.size(), 0.0);
  joint_pub_.publish(stop);
  events_.push_back(fmt::format("{:.2f} s: stopped the arm (zero velocity)", time_));
}

void BaxterRosExecutor::command_gripper(bool close) {
  baxter_core_msgs::EndEffectorCommand c;
  c.id = o_.gripper_id;
  c.command = close ? baxter_core_msgs::EndEffectorCommand::CMD_GRIP : baxter_core_msgs::EndEffectorCommand::CMD_RELEASE;
  c.sender = "pipe";
  c.sequence = static_cast<uint32_t>(commands_);
  gripper_pub_.publish(c);
  command_closed_ = close;
  events_.push_back(fmt::format("{:.2f} s: gripper {}", time_, c.command));
}

void BaxterRosExecutor::run(const JointTrajectory& t) {
  const Eigen::Index n = t.samples();
  if (n == 0) return;
  if (t.positions.rows() != n || t.positions.cols() != 7 || t.gripper.size() != n || t.labels.size() != static_cast<size_t>(n))
    throw Error(fmt::format("ros.baxter: trajectory with {} times, positions {}x{}, {} gripper values, {} labels", n,
                            t.positions.rows(), t.positions.cols(), t.gripper.size(), t.labels.size()));
  for (Eigen::Index k = 1; k < n; ++k)
    if (!(t.time(k) > t.time(k - 1))) throw Error(fmt::format("ros.baxter: trajectory time does not increase at sample {}", k));
  // A trajectory must start where the arm is, or the first command would jerk it there.
  const ArmJoints start = joints();
  for (Eigen::Index j = 0; j < 7; ++j) {
    const double error = std::abs(t.positions(0, j) - start(j));
    if (error > o_.max_start_error)
      throw Error(fmt::format("ros.baxter: the trajectory starts {:.3f} rad from the arm's measured {} (max_start_error {} rad)",
                              error, names_[static_cast<size_t>(j)], o_.max_start_error));
  }
  const double stroke = request_.robot->gripper.stroke;
  const auto t0 = Clock::now();
  baxter_core_msgs::JointCommand command;
  command.mode = baxter_core_msgs::JointCommand::POSITION_MODE;
  command.names = names_;
  command.command.resize(7);
  const double begin = time_;
  try {
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t.time(k) - t.time(0)));
      while (Clock::now() < due) {
        if (request_.cancelled && request_.cancelled()) throw Cancelled();
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(10)));
      }
      if (request_.cancelled && request_.cancelled()) throw Cancelled();
      {
        std::lock_guard<std::mutex> lock(state_->mutex);
        const double age = std::chrono::duration<double>(Clock::now() - state_->joints_at).count();
        if (age > o_.state_timeout)
          throw Error(fmt::format("ros.baxter: no joint states on {} for {:.2f} s while moving", o_.joint_states, age));
      }
      const bool close = t.gripper(k) < 0.5 * stroke;
      if (close != command_closed_) command_gripper(close);
      for (Eigen::Index j = 0; j < 7; ++j) command.command[static_cast<size_t>(j)] = t.positions(k, j);
      joint_pub_.publish(command);
      ++commands_;
      if (k == n - 1) last_rate_ = n > 1 ? static_cast<double>(n - 1) / seconds_since(t0) : 0;
      time_ = begin + (t.time(k) - t.time(0));
      SensorSample sample;
      sample.time = time_;
      {
        std::lock_guard<std::mutex> lock(state_->mutex);
        sample.wrench = state_->wrench;
      }
      sample.gripper = gripper_reading_now();
      sample.label = t.labels[static_cast<size_t>(k)];
      log_.push_back(std::move(sample));
    }
  } catch (...) {
    stop_arm();
    throw;
  }
  events_.push_back(fmt::format("{:.2f} s: {} joint commands at {:.1f} Hz", time_, n, last_rate_));
}

}  // namespace pipeline::rosbridge
