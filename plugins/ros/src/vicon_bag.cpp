#include "vicon_bag.h"

#include <geometry_msgs/TransformStamped.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <set>

namespace pipeline::rosbridge {

std::string vicon_topic(const std::string& prefix, const std::string& body) {
  const auto colon = body.find(':');
  if (colon == std::string::npos) return prefix + "/" + body + "/" + body;
  return prefix + "/" + body.substr(0, colon) + "/" + body.substr(colon + 1);
}

std::string vicon_body(const std::string& prefix, const std::string& topic) {
  if (topic.rfind(prefix + "/", 0) != 0) return "";
  const std::string rest = topic.substr(prefix.size() + 1);
  const auto slash = rest.find('/');
  if (slash == std::string::npos || rest.find('/', slash + 1) != std::string::npos) return "";
  const std::string subject = rest.substr(0, slash), segment = rest.substr(slash + 1);
  return subject == segment ? subject : subject + ":" + segment;
}

MocapRecording read_vicon_bag(const std::filesystem::path& file, const ViconBagOptions& o) {
  BagReader bag(file);
  std::vector<std::string> bodies = o.bodies;
  if (bodies.empty()) {
    for (const auto& [topic, type] : bag.topics())
      if (type == "geometry_msgs/TransformStamped" && !vicon_body(o.prefix, topic).empty())
        bodies.push_back(vicon_body(o.prefix, topic));
    if (bodies.empty())
      throw Error(fmt::format("{}: no geometry_msgs/TransformStamped topics under '{}'", file.string(), o.prefix));
  }
  std::vector<std::string> topics;
  for (const auto& b : bodies) topics.push_back(vicon_topic(o.prefix, b));
  bag.require(topics);

  using Pose = std::pair<Eigen::Vector3d, Eigen::Vector4d>;
  std::vector<std::map<ros::Time, Pose>> samples(bodies.size());
  std::set<ros::Time> stamps;
  for (size_t b = 0; b < bodies.size(); ++b) {
    bag.each<geometry_msgs::TransformStamped>(topics[b], [&](const geometry_msgs::TransformStamped& m, const ros::Time&) {
      const auto& t = m.transform.translation;
      const auto& q = m.transform.rotation;
      samples[b][m.header.stamp] = {Eigen::Vector3d(t.x, t.y, t.z), Eigen::Vector4d(q.w, q.x, q.y, q.z)};
      stamps.insert(m.header.stamp);
    });
  }
  MocapRecording r;
  r.id = file.stem().string();
  const auto n = static_cast<Eigen::Index>(stamps.size());
  r.time.resize(n);
  Eigen::Index k = 0;
  for (const ros::Time& s : stamps) r.time(k++) = to_seconds(s, o.time_origin);
  for (size_t b = 0; b < bodies.size(); ++b) {
    RigidBodyTrack track;
    track.name = bodies[b];
    track.position = Eigen::MatrixX3d::Zero(n, 3);
    track.orientation = Eigen::MatrixX4d::Zero(n, 4);
    track.orientation.col(0).setOnes();
    track.valid.assign(static_cast<size_t>(n), false);
    k = 0;
    for (const ros::Time& s : stamps) {
      auto it = samples[b].find(s);
      if (it != samples[b].end()) {
        track.position.row(k) = it->second.first.transpose();
        track.orientation.row(k) = it->second.second.transpose();
        track.valid[static_cast<size_t>(k)] = true;
      }
      ++k;
    }
    fill_short_gaps(track, r.time, o.max_gap);
    r.bodies.push_back(std::move(track));
  }
  return r;
}

void write_vicon_bag(rosbag::Bag& bag, const MocapRecording& r, const ViconBagOptions& o) {
  const Eigen::Index n = r.time.size();
  for (const RigidBodyTrack& b : r.bodies) {
    if (b.position.rows() != n || b.orientation.rows() != n || b.valid.size() != static_cast<size_t>(n))
      throw Error(fmt::format("mocap recording '{}', body '{}': tracks do not have {} frames", r.id, b.name, n));
    if (!o.bodies.empty() && std::find(o.bodies.begin(), o.bodies.end(), b.name) == o.bodies.end()) continue;
    const std::string topic = vicon_topic(o.prefix, b.name);
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!b.valid[static_cast<size_t>(k)]) continue;  // an occluded body is not published
      geometry_msgs::TransformStamped m;
      m.header.stamp = to_stamp(r.time(k), o.time_origin, fmt::format("mocap recording '{}', frame {}", r.id, k));
      m.header.seq = static_cast<uint32_t>(k);
      m.header.frame_id = "world";
      m.child_frame_id = topic.substr(1);
      m.transform.translation.x = b.position(k, 0);
      m.transform.translation.y = b.position(k, 1);
      m.transform.translation.z = b.position(k, 2);
      m.transform.rotation.w = b.orientation(k, 0);
      m.transform.rotation.x = b.orientation(k, 1);
      m.transform.rotation.y = b.orientation(k, 2);
      m.transform.rotation.z = b.orientation(k, 3);
      bag.write(topic, record_time(m.header.stamp), m);
    }
  }
}

size_t fill_short_gaps(RigidBodyTrack& track, const Eigen::VectorXd& time, double max_gap) {
  size_t filled = 0;
  const auto n = static_cast<size_t>(time.size());
  size_t last_valid = n;  // none yet
  for (size_t k = 0; k < n; ++k) {
    if (!track.valid[k]) continue;
    if (last_valid != n && k > last_valid + 1 && time(static_cast<Eigen::Index>(k)) - time(static_cast<Eigen::Index>(last_valid)) <= max_gap) {
      const auto a = static_cast<Eigen::Index>(last_valid), b = static_cast<Eigen::Index>(k);
      const Eigen::Vector4d qa4 = track.orientation.row(a).transpose(), qb4 = track.orientation.row(b).transpose();
      const Eigen::Quaterniond qa(qa4(0), qa4(1), qa4(2), qa4(3)), qb(qb4(0), qb4(1), qb4(2), qb4(3));
      for (Eigen::Index j = a + 1; j < b; ++j) {
        const double u = (time(j) - time(a)) / (time(b) - time(a));
        track.position.row(j) = (1 - u) * track.position.row(a) + u * track.position.row(b);
        const Eigen::Quaterniond q = qa.slerp(u, qb);
        track.orientation.row(j) << q.w(), q.x(), q.y(), q.z();
        track.valid[static_cast<size_t>(j)] = true;
        ++filled;
      }
    }
    last_valid = k;
  }
  return filled;
}

}  // namespace pipeline::rosbridge
