#include "vicon_bag.h"

#include <geometry_msgs/TransformStamped.h>
#include <tf2_msgs/TFMessage.h>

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

ViconSource parse_vicon_source(const std::string& name) {
  if (name == "auto") return ViconSource::automatic;
  if (name == "topics") return ViconSource::topics;
  if (name == "tf") return ViconSource::tf;
  throw Error(fmt::format("unknown Vicon source '{}' (expected auto, topics or tf)", name));
}

namespace {

using Pose = std::pair<Eigen::Vector3d, Eigen::Vector4d>;
using BodySamples = std::vector<std::pair<std::string, std::map<ros::Time, Pose>>>;  // per body: stamp -> pose

Pose pose_of(const geometry_msgs::Transform& m) {
  const auto& t = m.translation;
  const auto& q = m.rotation;
  return {Eigen::Vector3d(t.x, t.y, t.z), Eigen::Vector4d(q.w, q.x, q.y, q.z)};
}

std::vector<std::string> body_topics_under(const BagReader& bag, const std::string& prefix) {
  std::vector<std::string> bodies;
  for (const auto& [topic, type] : bag.topics())
    if (type == "geometry_msgs/TransformStamped" && !vicon_body(prefix, topic).empty()) bodies.push_back(vicon_body(prefix, topic));
  return bodies;
}

BodySamples from_topics(BagReader& bag, const ViconBagOptions& o) {
  std::vector<std::string> bodies = o.bodies.empty() ? body_topics_under(bag, o.prefix) : o.bodies;
  if (bodies.empty())
    throw Error(fmt::format("{}: no geometry_msgs/TransformStamped topics under '{}'{}", bag.file().string(), o.prefix,
                            o.source == ViconSource::automatic ? fmt::format(" and no '{}' topic", o.tf_topic) : ""));
  std::vector<std::string> topics;
  for (const auto& b : bodies) topics.push_back(vicon_topic(o.prefix, b));
  bag.require(topics);
  BodySamples samples;
  for (size_t b = 0; b < bodies.size(); ++b) {
    samples.emplace_back(bodies[b], std::map<ros::Time, Pose>{});
    bag.each<geometry_msgs::TransformStamped>(topics[b], [&](const geometry_msgs::TransformStamped& m, const ros::Time&) {
      samples.back().second[m.header.stamp] = pose_of(m.transform);
    });
  }
  return samples;
}

BodySamples from_tf(BagReader& bag, const ViconBagOptions& o) {
  bag.require({o.tf_topic});
  std::map<std::string, std::map<ros::Time, Pose>> found;
  std::set<std::string> other_frames;
  bag.each<tf2_msgs::TFMessage>(o.tf_topic, [&](const tf2_msgs::TFMessage& m, const ros::Time&) {
    for (const geometry_msgs::TransformStamped& t : m.transforms) {
      // tf2 frame ids carry no leading slash; tf1 publishers often wrote one.
      const std::string child = t.child_frame_id.rfind('/', 0) == 0 ? t.child_frame_id.substr(1) : t.child_frame_id;
      const std::string body = vicon_body(o.prefix, "/" + child);
      if (body.empty()) {
        other_frames.insert(child);
        continue;
      }
      if (!o.bodies.empty() && std::find(o.bodies.begin(), o.bodies.end(), body) == o.bodies.end()) continue;
      found[body][t.header.stamp] = pose_of(t.transform);
    }
  });
  std::vector<std::string> bodies = o.bodies, missing;
  if (bodies.empty())
    for (const auto& [body, poses] : found) bodies.push_back(body);
  for (const auto& b : bodies)
    if (!found.count(b)) missing.push_back("'" + vicon_topic(o.prefix, b).substr(1) + "'");
  if (bodies.empty() || !missing.empty()) {
    std::vector<std::string> have;
    for (const auto& [body, poses] : found) have.push_back("'" + vicon_topic(o.prefix, body).substr(1) + "'");
    for (const auto& f : other_frames) have.push_back("'" + f + "'");
    throw Error(fmt::format("{}: topic '{}' has no transform to {}; its child frames are {}", bag.file().string(), o.tf_topic,
                            missing.empty() ? fmt::format("a frame under '{}/'", o.prefix.substr(1)) : fmt::format("{}", fmt::join(missing, ", ")),
                            have.empty() ? std::string("none") : fmt::format("{}", fmt::join(have, ", "))));
  }
  BodySamples samples;
  for (const auto& b : bodies) samples.emplace_back(b, std::move(found[b]));
  return samples;
}

}  // namespace

MocapRecording read_vicon_bag(const std::filesystem::path& file, const ViconBagOptions& o) {
  BagReader bag(file);
  ViconSource source = o.source;
  if (source == ViconSource::automatic)
    source = !body_topics_under(bag, o.prefix).empty() || !bag.has(o.tf_topic) ? ViconSource::topics : ViconSource::tf;
  const BodySamples samples = source == ViconSource::topics ? from_topics(bag, o) : from_tf(bag, o);

  std::set<ros::Time> stamps;
  for (const auto& [body, poses] : samples)
    for (const auto& [stamp, pose] : poses) stamps.insert(stamp);
  MocapRecording r;
  r.id = file.stem().string();
  const auto n = static_cast<Eigen::Index>(stamps.size());
  r.time.resize(n);
  Eigen::Index k = 0;
  for (const ros::Time& s : stamps) r.time(k++) = to_seconds(s, o.time_origin);
  for (const auto& [body, poses] : samples) {
    RigidBodyTrack track;
    track.name = body;
    track.position = Eigen::MatrixX3d::Zero(n, 3);
    track.orientation = Eigen::MatrixX4d::Zero(n, 4);
    track.orientation.col(0).setOnes();
    track.valid.assign(static_cast<size_t>(n), false);
    k = 0;
    for (const ros::Time& s : stamps) {
      auto it = poses.find(s);
      if (it != poses.end()) {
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
