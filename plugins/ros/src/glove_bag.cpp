#include "glove_bag.h"

#include <fsr_glove/glove.h>
#include <geometry_msgs/PoseArray.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pipeline::rosbridge {

BagClock parse_bag_clock(const std::string& name) {
  if (name == "receive") return BagClock::receive;
  if (name == "header") return BagClock::header;
  throw Error(fmt::format("unknown clock '{}' (expected receive or header)", name));
}

namespace {

constexpr int kFingerSensors = 10;  // firmware order: 5 fingers x (proximal, distal), then the palm

// Segment and slot of a firmware sensor index.
std::pair<int, int> slot(int sensor) {
  if (sensor < kFingerSensors) return {sensor / 2, sensor % 2};
  return {5 + (sensor - kFingerSensors) / 4, (sensor - kFingerSensors) % 4};
}

// The time of one message under the chosen clock.
class Clock {
 public:
  Clock(const GloveBagOptions& o, std::string where) : o_(o), where_(std::move(where)) {}
  double operator()(const ros::Time& header, const ros::Time& receive, const std::string& topic, size_t index) const {
    if (o_.clock == BagClock::receive) return to_seconds(receive, o_.time_origin);
    if (header.isZero())
      throw Error(fmt::format("{}: topic '{}', message {}: header stamp unset (the glove driver leaves its IMU tracker's "
                              "header empty); read with clock: receive",
                              where_, topic, index));
    return to_seconds(header, o_.time_origin);
  }

 private:
  const GloveBagOptions& o_;
  std::string where_;
};

// Stable by time: under the header clock messages need not arrive in stamp order.
void sort_by_time(SampleStream& s) {
  std::vector<size_t> order(s.time.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.time[a] < s.time[b]; });
  SampleStream sorted{s.name, {}, Eigen::MatrixXd(s.values.rows(), s.values.cols()), s.quaternions};
  for (size_t r = 0; r < order.size(); ++r) {
    sorted.time.push_back(s.time[order[r]]);
    sorted.values.row(static_cast<Eigen::Index>(r)) = s.values.row(static_cast<Eigen::Index>(order[r]));
  }
  s = std::move(sorted);
}

// An IMU orientation (x, y, z, w on the wire) as w x y z, as published; an IMU that has not
// converged publishes zeros, which no interpolation can use.
Eigen::Vector4d orientation(const geometry_msgs::Quaternion& q, const std::string& where, const std::string& topic,
                            size_t index, int imu) {
  const Eigen::Vector4d v(q.w, q.x, q.y, q.z);
  const double norm = v.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1) > 0.1)
    throw Error(fmt::format("{}: topic '{}', message {}: IMU {} ({}) orientation has norm {:.3g}, not a unit quaternion",
                            where, topic, index, imu, GloveLayout::kLinks[static_cast<size_t>(imu)], norm));
  return v;
}

SampleStream read_forces(BagReader& bag, const GloveBagOptions& o, const Clock& clock) {
  const std::string& topic = o.topics.force;
  SampleStream s{topic, {}, {}, false};
  std::vector<Eigen::Matrix<double, 1, GloveLayout::kForceSensors>> rows;
  bag.each<fsr_glove::glove>(topic, [&](const fsr_glove::glove& m, const ros::Time& received) {
    const size_t index = rows.size();
    s.time.push_back(clock(m.header.stamp, received, topic, index));
    Eigen::Matrix<double, 1, GloveLayout::kForceSensors> v;
    for (int sensor = 0; sensor < GloveLayout::kForceSensors; ++sensor) {
      const auto [segment, k] = slot(sensor);
      v(sensor) = m.segments[static_cast<size_t>(segment)].force[static_cast<size_t>(k)];
      if (!std::isfinite(v(sensor)))
        throw Error(fmt::format("{}: topic '{}', message {}: sensor {} is not finite", bag.file().string(), topic, index, sensor));
    }
    rows.push_back(v);
  });
  s.values.resize(static_cast<Eigen::Index>(rows.size()), GloveLayout::kForceSensors);
  for (size_t r = 0; r < rows.size(); ++r) s.values.row(static_cast<Eigen::Index>(r)) = rows[r];
  sort_by_time(s);
  return s;
}

SampleStream read_pose_array(BagReader& bag, const GloveBagOptions& o, const Clock& clock) {
  const std::string& topic = o.topics.imu;
  const std::string where = bag.file().string();
  SampleStream s{topic, {}, {}, true};
  std::vector<Eigen::Matrix<double, 1, 4 * GloveLayout::kImus>> rows;
  bag.each<geometry_msgs::PoseArray>(topic, [&](const geometry_msgs::PoseArray& m, const ros::Time& received) {
    const size_t index = rows.size();
    if (m.poses.size() != GloveLayout::kImus)
      throw Error(fmt::format("{}: topic '{}', message {}: {} poses, the glove has {} IMUs", where, topic, index,
                              m.poses.size(), GloveLayout::kImus));
    s.time.push_back(clock(m.header.stamp, received, topic, index));
    Eigen::Matrix<double, 1, 4 * GloveLayout::kImus> q;
    for (int i = 0; i < GloveLayout::kImus; ++i)
      q.segment<4>(4 * i) = orientation(m.poses[static_cast<size_t>(i)].orientation, where, topic, index, i).transpose();
    rows.push_back(q);
  });
  s.values.resize(static_cast<Eigen::Index>(rows.size()), 4 * GloveLayout::kImus);
  for (size_t r = 0; r < rows.size(); ++r) s.values.row(static_cast<Eigen::Index>(r)) = rows[r];
  sort_by_time(s);
  return s;
}

SampleStream read_imu(BagReader& bag, const std::string& topic, int imu, const Clock& clock) {
  SampleStream s{topic, {}, {}, true};
  std::vector<Eigen::Vector4d> rows;
  bag.each<sensor_msgs::Imu>(topic, [&](const sensor_msgs::Imu& m, const ros::Time& received) {
    s.time.push_back(clock(m.header.stamp, received, topic, rows.size()));
    rows.push_back(orientation(m.orientation, bag.file().string(), topic, rows.size(), imu));
  });
  s.values.resize(static_cast<Eigen::Index>(rows.size()), 4);
  for (size_t r = 0; r < rows.size(); ++r) s.values.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  sort_by_time(s);
  return s;
}

}  // namespace

GloveBagRead read_glove_bag(const std::filesystem::path& file, const GloveBagOptions& o) {
  BagReader bag(file);
  const std::string where = file.string();
  const bool per_imu = !o.topics.imus.empty();
  if (per_imu && o.topics.imus.size() != GloveLayout::kImus)
    throw Error(fmt::format("{}: {} IMU topics given, the glove has {} IMUs (in the order of hand.yaml)", where,
                            o.topics.imus.size(), GloveLayout::kImus));
  std::vector<std::string> needed{o.topics.force};
  if (per_imu)
    needed.insert(needed.end(), o.topics.imus.begin(), o.topics.imus.end());
  else
    needed.push_back(o.topics.imu);
  bag.require(needed);

  const Clock clock(o, where);
  std::vector<SampleStream> streams{read_forces(bag, o, clock)};
  if (per_imu)
    for (int i = 0; i < GloveLayout::kImus; ++i) streams.push_back(read_imu(bag, o.topics.imus[static_cast<size_t>(i)], i, clock));
  else
    streams.push_back(read_pose_array(bag, o, clock));
  Resampled r = resample(streams, o.resampling, where);

  GloveBagRead out;
  out.resampling = r.report;
  GloveRecording& g = out.recording;
  g.id = file.stem().string();
  g.time = r.time;
  g.voltages = std::move(r.values[0]);
  // pipe's earlier writer put the divider voltages in glove_msgs/Glove; the driver publishes the
  // firmware law's output.
  g.force_unit = bag.type(o.topics.force) == "glove_msgs/Glove" ? ForceUnit::volts : ForceUnit::firmware;
  if (per_imu) {
    g.quaternions.resize(g.time.size(), 4 * GloveLayout::kImus);
    for (int i = 0; i < GloveLayout::kImus; ++i) g.quaternions.middleCols<4>(4 * i) = r.values[static_cast<size_t>(i) + 1];
  } else {
    g.quaternions = std::move(r.values[1]);
  }

  const Eigen::Index n = g.time.size();
  if (bag.has(o.topics.status)) {
    std::vector<std::pair<double, std::string>> marks;
    bag.each<std_msgs::String>(o.topics.status, [&](const std_msgs::String& m, const ros::Time& t) {
      marks.emplace_back(to_seconds(t, o.time_origin), m.data);
    });
    for (size_t i = 0; i < marks.size(); ++i) {
      if (marks[i].second.empty()) continue;
      const double end = i + 1 < marks.size() ? marks[i + 1].first : g.time(n - 1);
      g.segments.push_back({marks[i].second, marks[i].first, end});
    }
  }
  if (bag.has(o.topics.info)) {
    bag.each<std_msgs::String>(o.topics.info, [&](const std_msgs::String& m, const ros::Time&) {
      try {
        g.info = nlohmann::json::parse(m.data);
      } catch (const nlohmann::json::exception& e) {
        throw Error(fmt::format("{}: topic '{}' is not JSON: {}", where, o.topics.info, e.what()));
      }
    });
  }
  return out;
}

void write_glove_bag(rosbag::Bag& bag, const GloveRecording& r, const GloveBagOptions& o) {
  const Eigen::Index n = r.time.size();
  const std::string where = fmt::format("glove recording '{}'", r.id);
  if (r.force_unit != ForceUnit::firmware)
    throw Error(fmt::format("{} holds volts and the glove driver's bags hold the firmware law's output: record "
                            "glove.calibrate's firmware_streams",
                            where));
  const Eigen::MatrixXd& force = r.voltages;
  if (force.rows() != n || force.cols() != GloveLayout::kForceSensors || r.quaternions.rows() != n ||
      r.quaternions.cols() != 4 * GloveLayout::kImus)
    throw Error(fmt::format("{}: {} times, forces {}x{}, quaternions {}x{} (expected n x {} and n x {})", where, n,
                            force.rows(), force.cols(), r.quaternions.rows(), r.quaternions.cols(),
                            GloveLayout::kForceSensors, 4 * GloveLayout::kImus));
  if (!r.info.empty()) {
    std_msgs::String info;
    info.data = r.info.dump();
    bag.write(o.topics.info, record_time(to_stamp(n > 0 ? r.time(0) : 0, o.time_origin, where)), info);
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    const ros::Time stamp = record_time(to_stamp(r.time(k), o.time_origin, fmt::format("{}, frame {}", where, k)));
    fsr_glove::glove g;
    g.header.stamp = stamp;
    g.header.seq = static_cast<uint32_t>(k);
    for (int s = 0; s < GloveLayout::kForceSensors; ++s) {
      const auto [segment, slot_index] = slot(s);
      g.segments[static_cast<size_t>(segment)].force[static_cast<size_t>(slot_index)] = static_cast<float>(force(k, s));
    }
    geometry_msgs::PoseArray p;  // the IMU tracker fills neither header nor positions
    p.poses.resize(GloveLayout::kImus);
    for (int i = 0; i < GloveLayout::kImus; ++i) {
      auto& q = p.poses[static_cast<size_t>(i)].orientation;
      q.w = r.quaternions(k, 4 * i);
      q.x = r.quaternions(k, 4 * i + 1);
      q.y = r.quaternions(k, 4 * i + 2);
      q.z = r.quaternions(k, 4 * i + 3);
    }
    bag.write(o.topics.force, stamp, g);
    bag.write(o.topics.imu, stamp, p);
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
