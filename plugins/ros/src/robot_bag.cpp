#include "robot_bag.h"

#include <pipe/vocab/windows.h>

#include <baxter_core_msgs/EndpointState.h>
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace pipeline::rosbridge {

namespace {

const std::array<const char*, 6> kWrenchColumns = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};

Wrench to_wrench(const geometry_msgs::Wrench& w) {
  Wrench v;
  v << w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z;
  return v;
}

geometry_msgs::Wrench to_msg(const Wrench& v) {
  geometry_msgs::Wrench w;
  w.force.x = v(0), w.force.y = v(1), w.force.z = v(2);
  w.torque.x = v(3), w.torque.y = v(4), w.torque.z = v(5);
  return w;
}

std::string prefixed(const std::string& side, const std::string& joint) {
  return joint.rfind(side + "_", 0) == 0 ? joint : side + "_" + joint;
}

// Calls f(stamp, record time, wrench) for each message of the wrench topic, whichever of the two
// types it holds.
template <class F>
void each_wrench(BagReader& bag, const std::string& topic, F&& f) {
  const std::string type = bag.type(topic);
  if (type == "baxter_core_msgs/EndpointState") {
    bag.each<baxter_core_msgs::EndpointState>(topic, [&](const baxter_core_msgs::EndpointState& m, const ros::Time& t) {
      f(m.header.stamp, t, to_wrench(m.wrench));
    });
  } else if (type == "geometry_msgs/WrenchStamped") {
    bag.each<geometry_msgs::WrenchStamped>(topic, [&](const geometry_msgs::WrenchStamped& m, const ros::Time& t) {
      f(m.header.stamp, t, to_wrench(m.wrench));
    });
  } else {
    throw Error(fmt::format("{}: topic '{}' holds {}, expected baxter_core_msgs/EndpointState or geometry_msgs/WrenchStamped",
                            bag.file().string(), topic, type));
  }
}

}  // namespace

WrenchType wrench_type_from_name(const std::string& name) {
  if (name == "EndpointState") return WrenchType::EndpointState;
  if (name == "WrenchStamped") return WrenchType::WrenchStamped;
  throw Error(fmt::format("unknown wrench message type '{}' (EndpointState, WrenchStamped)", name));
}

const char* wrench_type_name(WrenchType type) {
  return type == WrenchType::EndpointState ? "EndpointState" : "WrenchStamped";
}

double gripper_reading(const GripperDescription& g, double opening) {
  return g.reading_open + (g.reading_closed - g.reading_open) * (1 - opening / g.stroke);
}

double gripper_opening(const GripperDescription& g, double reading) {
  return g.stroke * (1 - (reading - g.reading_open) / (g.reading_closed - g.reading_open));
}

RobotLog read_robot_log(const std::filesystem::path& file, const RobotTopics& topics, double origin) {
  BagReader bag(file);
  bag.require({topics.wrench, topics.joint_states, topics.status});
  // Everything in record order; at equal times the state (label, gripper) comes before the
  // wrench, so that a recording written in one instant per row reads back row for row.
  struct Event {
    ros::Time at;
    int order;  // 0 label, 1 gripper, 2 wrench
    std::string label;
    double gripper = 0;
    ros::Time stamp;
    Wrench wrench;
  };
  std::vector<Event> events;
  bag.each<std_msgs::String>(topics.status, [&](const std_msgs::String& m, const ros::Time& t) {
    events.push_back({t, 0, m.data, 0, {}, {}});
  });
  size_t gripper_messages = 0;
  bag.each<sensor_msgs::JointState>(topics.joint_states, [&](const sensor_msgs::JointState& m, const ros::Time& t) {
    for (size_t i = 0; i < m.name.size() && i < m.position.size(); ++i)
      if (m.name[i] == topics.gripper_joint) {
        events.push_back({t, 1, {}, m.position[i], {}, {}});
        ++gripper_messages;
      }
  });
  if (gripper_messages == 0)
    throw Error(fmt::format("{}: topic '{}' never names the gripper joint '{}'", file.string(), topics.joint_states,
                            topics.gripper_joint));
  each_wrench(bag, topics.wrench, [&](const ros::Time& stamp, const ros::Time& t, const Wrench& w) {
    events.push_back({t, 2, {}, 0, stamp, w});
  });
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.at < b.at || (a.at == b.at && a.order < b.order); });
  RobotLog log;
  bool have_label = false, have_gripper = false;
  RobotLogRow state;
  for (const Event& e : events) {
    if (e.order == 0) state.action = e.label, have_label = true;
    if (e.order == 1) state.gripper = e.gripper, have_gripper = true;
    if (e.order == 2 && have_label && have_gripper) {
      RobotLogRow row = state;
      row.time = to_seconds(e.stamp, origin);
      row.wrench = e.wrench;
      log.push_back(std::move(row));
    }
  }
  if (log.empty())
    throw Error(fmt::format("{}: no wrench message on '{}' follows both a label on '{}' and a gripper reading",
                            file.string(), topics.wrench, topics.status));
  return log;
}

void write_robot_log(rosbag::Bag& bag, const RobotLog& log, const RobotTopics& topics, double origin) {
  for (size_t i = 0; i < log.size(); ++i) {
    const RobotLogRow& row = log[i];
    const ros::Time stamp = to_stamp(row.time, origin, fmt::format("robot log, row {}", i));
    const ros::Time at = record_time(stamp);
    if (i == 0 || row.action != log[i - 1].action) {
      std_msgs::String label;
      label.data = row.action;
      bag.write(topics.status, at, label);
    }
    if (i == 0 || row.gripper != log[i - 1].gripper) {
      sensor_msgs::JointState g;
      g.header.stamp = stamp;
      g.name = {topics.gripper_joint};
      g.position = {row.gripper};
      bag.write(topics.joint_states, at, g);
    }
    // The log has a wrench but no end-point pose, so it is written as WrenchStamped.
    geometry_msgs::WrenchStamped m;
    m.header.stamp = stamp;
    m.header.seq = static_cast<uint32_t>(i);
    m.header.frame_id = topics.side + "_hand";
    m.wrench = to_msg(row.wrench);
    bag.write(topics.wrench, at, m);
  }
}

Table robot_log_table(const std::vector<std::pair<std::string, RobotLog>>& trials) {
  std::vector<std::string> trial, action;
  std::vector<double> time, gripper;
  std::vector<std::vector<double>> wrench(6);
  for (const auto& [name, log] : trials)
    for (const RobotLogRow& r : log) {
      trial.push_back(name);
      time.push_back(r.time);
      for (size_t c = 0; c < 6; ++c) wrench[c].push_back(r.wrench(static_cast<Eigen::Index>(c)));
      gripper.push_back(r.gripper);
      action.push_back(r.action);
    }
  Table t;
  t.add("trial", trial).add("time", time);
  for (size_t c = 0; c < 6; ++c) t.add(kWrenchColumns[c], wrench[c]);
  t.add("gripper", gripper).add("action", action);
  return t;
}

std::vector<std::pair<std::string, RobotLog>> robot_logs_from_table(const Table& t, const std::string& default_trial) {
  const auto& time = t.numbers("time");
  const auto& gripper = t.numbers("gripper");
  const auto& action = t.strings("action");
  std::array<const std::vector<double>*, 6> w{};
  for (size_t c = 0; c < 6; ++c) w[c] = &t.numbers(kWrenchColumns[c]);
  std::vector<std::pair<std::string, RobotLog>> out;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < t.rows(); ++i) {
    const std::string trial = t.has("trial") ? t.strings("trial")[i] : default_trial;
    auto [it, fresh] = index.emplace(trial, out.size());
    if (fresh) out.push_back({trial, {}});
    RobotLogRow r;
    r.time = time[i];
    for (size_t c = 0; c < 6; ++c) r.wrench(static_cast<Eigen::Index>(c)) = (*w[c])[i];
    r.gripper = gripper[i];
    r.action = action[i];
    for (double v : {r.time, r.gripper})
      if (!std::isfinite(v)) throw Error(fmt::format("robot log, row {}: a value is not finite", i));
    out[it->second].second.push_back(std::move(r));
  }
  return out;
}

Table action_instances(const std::vector<std::pair<std::string, RobotLog>>& trials) {
  std::vector<std::string> trial, action, next;
  std::vector<std::vector<double>> state(7);
  for (const auto& [name, log] : trials) {
    for (size_t i = 0; i < log.size(); ++i)
      if (human_action_index(log[i].action) < 0)
        throw Error(fmt::format("trial '{}', row {}: '{}' is not an action name", name, i, log[i].action));
    std::vector<size_t> starts = {0};
    for (size_t i = 1; i < log.size(); ++i)
      if (log[i].action != log[i - 1].action) starts.push_back(i);
    for (size_t k = 0; k < starts.size() && !log.empty(); ++k) {
      const bool last = k + 1 == starts.size();
      const RobotLogRow& post = log[last ? log.size() - 1 : starts[k + 1]];
      trial.push_back(name);
      action.push_back(log[starts[k]].action);
      next.push_back(last ? "end" : log[starts[k + 1]].action);
      for (size_t c = 0; c < 6; ++c) state[c].push_back(post.wrench(static_cast<Eigen::Index>(c)));
      state[6].push_back(post.gripper);
    }
  }
  Table t;
  t.add("trial", trial).add("action", action).add("next_action", next);
  for (size_t c = 0; c < 6; ++c) t.add(kWrenchColumns[c], state[c]);
  t.add("gripper", state[6]);
  return t;
}

JointTrajectory read_joint_states(const std::filesystem::path& file, const RobotTopics& topics,
                                  const std::vector<std::string>& arm_joints, const GripperDescription& gripper,
                                  double origin) {
  if (arm_joints.size() != 7) throw Error(fmt::format("{} arm joints given, a Baxter arm has 7", arm_joints.size()));
  BagReader bag(file);
  bag.require({topics.joint_states});
  std::vector<std::pair<ros::Time, std::string>> labels;
  if (bag.has(topics.status))
    bag.each<std_msgs::String>(topics.status, [&](const std_msgs::String& m, const ros::Time& t) { labels.emplace_back(t, m.data); });
  std::vector<double> time, open;
  std::vector<Eigen::Matrix<double, 1, 7>> rows;
  std::vector<std::string> row_labels;
  double opening = gripper.stroke;  // open until a reading says otherwise
  size_t next_label = 0;
  std::string label;
  bag.each<sensor_msgs::JointState>(topics.joint_states, [&](const sensor_msgs::JointState& m, const ros::Time& t) {
    while (next_label < labels.size() && !(t < labels[next_label].first)) label = labels[next_label++].second;
    std::map<std::string, double> position;
    for (size_t i = 0; i < m.name.size() && i < m.position.size(); ++i) position[m.name[i]] = m.position[i];
    auto g = position.find(topics.gripper_joint);
    if (g != position.end()) opening = gripper_opening(gripper, g->second);
    Eigen::Matrix<double, 1, 7> q;
    for (size_t j = 0; j < 7; ++j) {
      auto it = position.find(prefixed(topics.side, arm_joints[j]));
      if (it == position.end()) return;  // not an arm message (e.g. the gripper alone)
      q(static_cast<Eigen::Index>(j)) = it->second;
    }
    const double s = to_seconds(m.header.stamp, origin);
    if (!time.empty() && !(s > time.back()))
      throw Error(fmt::format("{}: topic '{}': arm joint states not increasing in time at {:.9f} s", file.string(),
                              topics.joint_states, s));
    time.push_back(s);
    rows.push_back(q);
    open.push_back(opening);
    row_labels.push_back(label);
  });
  if (rows.empty())
    throw Error(fmt::format("{}: no message on '{}' carries all seven {} arm joints", file.string(), topics.joint_states,
                            topics.side));
  JointTrajectory j;
  j.joint_names = arm_joints;
  const auto n = static_cast<Eigen::Index>(rows.size());
  j.time = Eigen::Map<const Eigen::VectorXd>(time.data(), n);
  j.gripper = Eigen::Map<const Eigen::VectorXd>(open.data(), n);
  j.positions.resize(n, 7);
  for (Eigen::Index k = 0; k < n; ++k) j.positions.row(k) = rows[static_cast<size_t>(k)];
  j.labels = row_labels;
  return j;
}

void write_joint_states(rosbag::Bag& bag, const JointTrajectory& t, const RobotTopics& topics,
                        const GripperDescription& gripper, double origin) {
  const Eigen::Index n = t.samples();
  if (t.positions.rows() != n || t.positions.cols() != static_cast<Eigen::Index>(t.joint_names.size()) ||
      t.gripper.size() != n || t.labels.size() != static_cast<size_t>(n))
    throw Error(fmt::format("joint trajectory: {} times, positions {}x{}, {} joint names, {} gripper values, {} labels",
                            n, t.positions.rows(), t.positions.cols(), t.joint_names.size(), t.gripper.size(),
                            t.labels.size()));
  for (Eigen::Index k = 0; k < n; ++k) {
    const ros::Time stamp = to_stamp(t.time(k), origin, fmt::format("joint trajectory, sample {}", k));
    if (k == 0 || t.labels[static_cast<size_t>(k)] != t.labels[static_cast<size_t>(k - 1)]) {
      std_msgs::String label;
      label.data = t.labels[static_cast<size_t>(k)];
      bag.write(topics.status, record_time(stamp), label);
    }
    sensor_msgs::JointState m;
    m.header.stamp = stamp;
    m.header.seq = static_cast<uint32_t>(k);
    for (size_t j = 0; j < t.joint_names.size(); ++j) {
      m.name.push_back(prefixed(topics.side, t.joint_names[j]));
      m.position.push_back(t.positions(k, static_cast<Eigen::Index>(j)));
    }
    m.name.push_back(topics.gripper_joint);
    m.position.push_back(gripper_reading(gripper, t.gripper(k)));
    bag.write(topics.joint_states, record_time(stamp), m);
  }
}

}  // namespace pipeline::rosbridge
