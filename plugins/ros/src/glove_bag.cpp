#include "glove_bag.h"

#include <glove_msgs/Glove.h>
#include <geometry_msgs/PoseArray.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::rosbridge {

namespace {

constexpr int kFingerSensors = 10;  // firmware order: 5 fingers x (proximal, distal), then the palm
constexpr int kSegments = 9;

// Segment and slot of a firmware sensor index.
std::pair<int, int> slot(int sensor) {
  if (sensor < kFingerSensors) return {sensor / 2, sensor % 2};
  return {5 + (sensor - kFingerSensors) / 4, (sensor - kFingerSensors) % 4};
}

struct StampedPoses {
  ros::Time stamp;
  Eigen::Matrix<double, 1, 4 * GloveLayout::kImus> q;
};

}  // namespace

GloveBagRead read_glove_bag(const std::filesystem::path& file, const GloveBagOptions& o) {
  BagReader bag(file);
  bag.require({o.topics.force, o.topics.imu});
  const std::string where = file.string();

  std::vector<StampedPoses> imu;
  size_t index = 0;
  bag.each<geometry_msgs::PoseArray>(o.topics.imu, [&](const geometry_msgs::PoseArray& m, const ros::Time&) {
    if (m.poses.size() != GloveLayout::kImus)
      throw Error(fmt::format("{}: topic '{}', message {}: {} poses, the glove has {} IMUs", where, o.topics.imu, index,
                              m.poses.size(), GloveLayout::kImus));
    StampedPoses s{m.header.stamp, {}};
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      const auto& q = m.poses[static_cast<size_t>(i)].orientation;
      s.q.segment<4>(4 * i) << q.w, q.x, q.y, q.z;
    }
    imu.push_back(s);
    ++index;
  });
  std::sort(imu.begin(), imu.end(), [](const StampedPoses& a, const StampedPoses& b) { return a.stamp < b.stamp; });

  struct Frame {
    ros::Time stamp;
    Eigen::Matrix<double, 1, GloveLayout::kForceSensors> v;
  };
  std::vector<Frame> frames;
  index = 0;
  bag.each<glove_msgs::Glove>(o.topics.force, [&](const glove_msgs::Glove& m, const ros::Time&) {
    Frame f{m.header.stamp, {}};
    for (int s = 0; s < GloveLayout::kForceSensors; ++s) {
      const auto [segment, k] = slot(s);
      const double v = m.segments[static_cast<size_t>(segment)].force[static_cast<size_t>(k)];
      if (!std::isfinite(v))
        throw Error(fmt::format("{}: topic '{}', message {}: sensor {} is not finite", where, o.topics.force, index, s));
      f.v(s) = v;
    }
    frames.push_back(f);
    ++index;
  });
  std::stable_sort(frames.begin(), frames.end(), [](const Frame& a, const Frame& b) { return a.stamp < b.stamp; });
  if (frames.empty()) throw Error(fmt::format("{}: topic '{}' has no messages", where, o.topics.force));

  GloveBagRead out;
  GloveRecording& r = out.recording;
  r.id = file.stem().string();
  std::vector<Eigen::Index> pairs;
  std::vector<size_t> kept;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (i > 0 && !(frames[i - 1].stamp < frames[i].stamp))
      throw Error(fmt::format("{}: topic '{}': two frames stamped {:.9f} s", where, o.topics.force, frames[i].stamp.toSec()));
    // The IMU frame nearest in time (the two topics come from one controller loop).
    auto it = std::lower_bound(imu.begin(), imu.end(), frames[i].stamp,
                               [](const StampedPoses& p, const ros::Time& t) { return p.stamp < t; });
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index best_index = -1;
    for (auto c : {it, it == imu.begin() ? it : it - 1}) {
      if (c == imu.end()) continue;
      const double d = std::abs((c->stamp - frames[i].stamp).toSec());
      if (d < best) best = d, best_index = c - imu.begin();
    }
    if (best_index < 0 || best > o.pair_tolerance) {
      ++out.unpaired;
      continue;
    }
    kept.push_back(i);
    pairs.push_back(best_index);
  }
  if (kept.empty())
    throw Error(fmt::format("{}: no '{}' frame has an '{}' frame within {} s", where, o.topics.force, o.topics.imu,
                            o.pair_tolerance));
  const auto n = static_cast<Eigen::Index>(kept.size());
  r.time.resize(n);
  r.voltages.resize(n, GloveLayout::kForceSensors);
  r.quaternions.resize(n, 4 * GloveLayout::kImus);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Frame& f = frames[kept[static_cast<size_t>(k)]];
    r.time(k) = to_seconds(f.stamp, o.time_origin);
    r.voltages.row(k) = f.v;
    r.quaternions.row(k) = imu[static_cast<size_t>(pairs[static_cast<size_t>(k)])].q;
  }

  if (bag.has(o.topics.status)) {
    std::vector<std::pair<double, std::string>> marks;
    bag.each<std_msgs::String>(o.topics.status, [&](const std_msgs::String& m, const ros::Time& t) {
      marks.emplace_back(to_seconds(t, o.time_origin), m.data);
    });
    for (size_t i = 0; i < marks.size(); ++i) {
      if (marks[i].second.empty()) continue;
      const double end = i + 1 < marks.size() ? marks[i + 1].first : r.time(n - 1);
      r.segments.push_back({marks[i].second, marks[i].first, end});
    }
  }
  if (bag.has(o.topics.info)) {
    bag.each<std_msgs::String>(o.topics.info, [&](const std_msgs::String& m, const ros::Time&) {
      try {
        r.info = nlohmann::json::parse(m.data);
      } catch (const nlohmann::json::exception& e) {
        throw Error(fmt::format("{}: topic '{}' is not JSON: {}", where, o.topics.info, e.what()));
      }
    });
  }
  return out;
}

void write_glove_bag(rosbag::Bag& bag, const GloveRecording& r, const GloveBagOptions& o) {
  const Eigen::Index n = r.time.size();
  if (r.voltages.rows() != n || r.voltages.cols() != GloveLayout::kForceSensors || r.quaternions.rows() != n ||
      r.quaternions.cols() != 4 * GloveLayout::kImus)
    throw Error(fmt::format("glove recording '{}': {} times, voltages {}x{}, quaternions {}x{} (expected n x {} and n x {})",
                            r.id, n, r.voltages.rows(), r.voltages.cols(), r.quaternions.rows(), r.quaternions.cols(),
                            GloveLayout::kForceSensors, 4 * GloveLayout::kImus));
  const std::string where = fmt::format("glove recording '{}'", r.id);
  if (!r.info.empty()) {
    std_msgs::String info;
    info.data = r.info.dump();
    bag.write(o.topics.info, record_time(to_stamp(n > 0 ? r.time(0) : 0, o.time_origin, where)), info);
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    const ros::Time stamp = to_stamp(r.time(k), o.time_origin, fmt::format("{}, frame {}", where, k));
    glove_msgs::Glove g;
    g.header.stamp = stamp;
    g.header.seq = static_cast<uint32_t>(k);
    g.header.frame_id = "glove";
    for (int s = 0; s < GloveLayout::kForceSensors; ++s) {
      const auto [segment, slot_index] = slot(s);
      g.segments[static_cast<size_t>(segment)].force[static_cast<size_t>(slot_index)] = static_cast<float>(r.voltages(k, s));
    }
    geometry_msgs::PoseArray p;
    p.header = g.header;
    p.poses.resize(GloveLayout::kImus);
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      auto& q = p.poses[static_cast<size_t>(i)].orientation;
      q.w = r.quaternions(k, 4 * i);
      q.x = r.quaternions(k, 4 * i + 1);
      q.y = r.quaternions(k, 4 * i + 2);
      q.z = r.quaternions(k, 4 * i + 3);
    }
    bag.write(o.topics.force, record_time(stamp), g);
    bag.write(o.topics.imu, record_time(stamp), p);
  }
  for (size_t i = 0; i < r.segments.size(); ++i) {
    const ActionSegment& s = r.segments[i];
    if (!(s.t_begin < s.t_end) || (i > 0 && s.t_begin < r.segments[i - 1].t_end))
      throw Error(fmt::format("{}, segment {} ({}, {} s to {} s): segments must be non-empty and in order without overlap",
                              where, i, s.action, s.t_begin, s.t_end));
    std_msgs::String m;
    m.data = s.action;
    bag.write(o.topics.status, record_time(to_stamp(s.t_begin, o.time_origin, where + ", segmentation")), m);
    const bool gap = i + 1 == r.segments.size() || r.segments[i + 1].t_begin != s.t_end;
    if (gap) {
      m.data.clear();
      bag.write(o.topics.status, record_time(to_stamp(s.t_end, o.time_origin, where + ", segmentation")), m);
    }
  }
}

}  // namespace pipeline::rosbridge
