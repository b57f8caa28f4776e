#include "hand_model.h"

#include <pipe/error.h>
#include <pipe/yaml.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

namespace pipeline::glove {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Heading of the thumb in the flat hand, from the middle finger's direction towards the radial
// side. The glove's files do not give it; 45 degrees is the rest posture of a flat hand.
constexpr double kThumbHeading = -45.0 * kDeg;

double positive(const YAML::Node& node, const char* key, const std::string& where) {
  if (!node || !node[key]) throw Error(fmt::format("{}: missing field '{}'", where, key));
  double v = 0;
  try {
    v = node[key].as<double>();
  } catch (const YAML::Exception&) {
    throw Error(fmt::format("{}: field '{}' is not a number", where, key));
  }
  if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("{}: field '{}' must be positive, is {}", where, key, v));
  return v;
}

JointLimits limits_deg(const YAML::Node& limits, const char* key, const std::string& file) {
  const YAML::Node n = limits[key];
  if (!n || !n.IsSequence() || n.size() != 2)
    throw Error(fmt::format("{}: joint_limits_deg.{} must be [min, max]", file, key));
  JointLimits l{n[0].as<double>() * kDeg, n[1].as<double>() * kDeg};
  if (!(l.min <= l.max)) throw Error(fmt::format("{}: joint_limits_deg.{} has min > max", file, key));
  return l;
}

int link_index(const std::string& name) {
  for (size_t i = 0; i < GloveLayout::kLinks.size(); ++i)
    if (name == GloveLayout::kLinks[i]) return static_cast<int>(i);
  throw Error(fmt::format("unknown hand link '{}'", name));
}

// The D-H frames of every joint of a chain, in the palm frame.
std::vector<Eigen::Isometry3d> chain_frames(const Chain& chain, const double* q) {
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d t = chain.base;
  for (size_t j = 0; j < chain.rows.size(); ++j) {
    t = t * dh_transform(chain.rows[j], q[j]);
    frames.push_back(t);
  }
  return frames;
}

int joint_offset(size_t chain) { return chain == 0 ? 0 : 3 + 4 * static_cast<int>(chain - 1); }

}  // namespace

Eigen::Isometry3d dh_transform(const DhRow& row, double q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(row.alpha, Eigen::Vector3d::UnitX()));
  t.translate(Eigen::Vector3d(row.a, 0, 0));
  t.rotate(Eigen::AngleAxisd(row.theta + q, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, row.d));
  return t;
}

HandModel load_hand_model(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = io::read_yaml(path);
  HandModel m;
  const YAML::Node palm = root["palm"];
  m.palm_width = positive(palm, "width", file + ": palm");
  m.palm_length = positive(palm, "length", file + ": palm");
  m.palm_height = positive(palm, "height", file + ": palm");
  m.grid_size = positive(palm, "force_grid_size", file + ": palm");
  if (palm["force_grid"]) {
    m.grid_rows = palm["force_grid"][0].as<int>();
    m.grid_cols = palm["force_grid"][1].as<int>();
  }
  if (m.grid_rows != 4 || m.grid_cols != 4) throw Error(fmt::format("{}: palm.force_grid must be [4, 4]", file));
  const double thumb_proximal = positive(root["thumb"], "proximal", file + ": thumb");
  const double thumb_distal = positive(root["thumb"], "distal", file + ": thumb");
  const double l1 = positive(root["finger"], "proximal", file + ": finger");
  const double l2 = positive(root["finger"], "middle", file + ": finger");
  const double l3 = positive(root["finger"], "distal", file + ": finger");
  const YAML::Node limits = root["joint_limits_deg"];
  if (!limits) throw Error(fmt::format("{}: missing joint_limits_deg", file));
  const JointLimits beta = limits_deg(limits, "beta", file), th1 = limits_deg(limits, "theta1", file),
                    th2 = limits_deg(limits, "theta2", file), th3 = limits_deg(limits, "theta3", file);

  // Thumb: CMC on the radial side of the palm, a quarter of the palm behind its centre.
  Chain thumb;
  thumb.name = "thumb";
  thumb.base.translate(Eigen::Vector3d(-m.palm_length / 4, -m.palm_width / 2, 0));
  thumb.base.rotate(Eigen::AngleAxisd(kThumbHeading, Eigen::Vector3d::UnitZ()));
  thumb.rows = {{0, 0, 0, 0}, {kPi / 2, 0, 0, 0}, {0, thumb_proximal, 0, 0}};
  thumb.limits = {beta, th1, th2};
  thumb.phalanges = {thumb_proximal, thumb_distal};
  thumb.phalanx_joint = {1, 2};
  thumb.links = {link_index("thumb_proximal"), link_index("thumb_distal")};
  m.chains.push_back(thumb);

  // Fingers: MCPs on the distal edge of the palm (d_x = length / 2), spread evenly across its
  // width, index on the radial (-y) side. Table 2.1 of the thesis, with the MCP flexion at the
  // MCP (a_1 = 0) and each phalanx's length the offset to the next joint (see README).
  const char* names[] = {"index", "middle", "ring", "pinky"};
  for (int f = 0; f < 4; ++f) {
    Chain c;
    c.name = names[f];
    const double dy = (f - 1.5) * m.palm_width / 4;
    c.base.translate(Eigen::Vector3d(m.palm_length / 2, dy, 0));
    c.rows = {{0, 0, 0, 0}, {kPi / 2, 0, 0, 0}, {0, l1, 0, 0}, {0, l2, 0, 0}};
    c.limits = {beta, th1, th2, th3};
    c.phalanges = {l1, l2, l3};
    c.phalanx_joint = {1, 2, 3};
    const std::string n = names[f];
    c.links = {link_index(n + "_proximal"), link_index(n + "_middle"), link_index(n + "_distal")};
    m.chains.push_back(c);
  }

  // Force sensors in firmware order: per finger (thumb first) proximal then distal, each at
  // the middle of its phalanx; then the 4x4 palm grid row by row, row 0 nearest the fingers,
  // column 0 on the radial side, on the palmar surface.
  int s = 0;
  for (const Chain& c : m.chains) {
    const std::vector<double> zeros(c.rows.size(), 0.0);
    const auto frames = chain_frames(c, zeros.data());
    for (int which : {0, static_cast<int>(c.phalanges.size()) - 1}) {
      const Eigen::Isometry3d& frame = frames[static_cast<size_t>(c.phalanx_joint[static_cast<size_t>(which)])];
      m.sensor_link[static_cast<size_t>(s)] = c.links[static_cast<size_t>(which)];
      m.sensor_offset[static_cast<size_t>(s)] = Eigen::Vector3d(c.phalanges[static_cast<size_t>(which)] / 2, 0, 0);
      m.sensor_normal[static_cast<size_t>(s)] = frame.linear().transpose() * Eigen::Vector3d::UnitZ();
      ++s;
    }
  }
  const double cell = m.grid_size / m.grid_cols;
  for (int r = 0; r < m.grid_rows; ++r)
    for (int col = 0; col < m.grid_cols; ++col, ++s) {
      m.sensor_link[static_cast<size_t>(s)] = 0;
      m.sensor_offset[static_cast<size_t>(s)] =
          Eigen::Vector3d((1.5 - r) * cell, (col - 1.5) * cell, m.palm_height / 2);
      m.sensor_normal[static_cast<size_t>(s)] = Eigen::Vector3d::UnitZ();
    }
  return m;
}

Eigen::VectorXd clamp_joints(const HandModel& model, const Eigen::VectorXd& q) {
  if (q.size() != GloveLayout::kJoints)
    throw Error(fmt::format("hand pose: {} joint angles, expected {}", q.size(), GloveLayout::kJoints));
  Eigen::VectorXd out = q;
  for (size_t c = 0; c < model.chains.size(); ++c)
    for (size_t j = 0; j < model.chains[c].limits.size(); ++j) {
      double& v = out(joint_offset(c) + static_cast<int>(j));
      v = std::min(std::max(v, model.chains[c].limits[j].min), model.chains[c].limits[j].max);
    }
  return out;
}

std::array<Eigen::Quaterniond, GloveLayout::kImus> relative_orientations(
    const Eigen::Ref<const Eigen::VectorXd>& now, const Eigen::Ref<const Eigen::VectorXd>& calibration) {
  if (now.size() != 4 * GloveLayout::kImus || calibration.size() != 4 * GloveLayout::kImus)
    throw Error(fmt::format("hand pose: expected {} quaternion components", 4 * GloveLayout::kImus));
  auto quat = [](const Eigen::Ref<const Eigen::VectorXd>& v, int i) {
    Eigen::Quaterniond q(v(4 * i), v(4 * i + 1), v(4 * i + 2), v(4 * i + 3));
    const double n = q.norm();
    if (!(n > 1e-6)) throw Error(fmt::format("hand pose: IMU {} ({}) has a zero quaternion", i, GloveLayout::kLinks[static_cast<size_t>(i)]));
    return Eigen::Quaterniond(q.coeffs() / n);
  };
  const Eigen::Quaterniond palm_now = quat(now, 0), palm_cal = quat(calibration, 0);
  std::array<Eigen::Quaterniond, GloveLayout::kImus> rel;
  for (int i = 0; i < GloveLayout::kImus; ++i)
    rel[static_cast<size_t>(i)] = (palm_now.conjugate() * quat(now, i) * quat(calibration, i).conjugate() * palm_cal).normalized();
  return rel;
}

Eigen::VectorXd joint_angles(const HandModel& model, const std::array<Eigen::Quaterniond, GloveLayout::kImus>& rel) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(GloveLayout::kJoints);
  for (size_t c = 0; c < model.chains.size(); ++c) {
    const Chain& chain = model.chains[c];
    const std::vector<double> zeros(chain.rows.size(), 0.0);
    const auto zero_frames = chain_frames(chain, zeros.data());
    const int at = joint_offset(c);
    // Proximal phalanx: its axis, seen in the chain's base frame, is
    // (cos beta cos theta1, sin beta cos theta1, sin theta1), and its flexion axis turns with beta
    // alone. Abduction is read from the flexion axis: the phalanx's own axis loses it near full
    // flexion, where it points along the base's z whatever beta is.
    const Eigen::Matrix3d base = chain.base.linear();
    const Eigen::Quaterniond& proximal = rel[static_cast<size_t>(chain.links[0])];
    const Eigen::Vector3d v = base.transpose() * (proximal * (base * Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d flexion_zero =
        base.transpose() * zero_frames[static_cast<size_t>(chain.phalanx_joint[0])].linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d flexion = base.transpose() * (proximal * (base * flexion_zero));
    q(at) = std::atan2(flexion_zero.x() * flexion.y() - flexion_zero.y() * flexion.x(),
                       flexion_zero.x() * flexion.x() + flexion_zero.y() * flexion.y());
    q(at + 1) = std::atan2(v.z(), v.x() * std::cos(q(at)) + v.y() * std::sin(q(at)));
    // Each further joint turns its phalanx about the parent's D-H z axis by theta.
    for (size_t p = 1; p < chain.links.size(); ++p) {
      const Eigen::Matrix3d r0 = zero_frames[static_cast<size_t>(chain.phalanx_joint[p - 1])].linear();
      const Eigen::Matrix3d w = r0.transpose() * rel[static_cast<size_t>(chain.links[p - 1])].toRotationMatrix().transpose() *
                                rel[static_cast<size_t>(chain.links[p])].toRotationMatrix() * r0;
      const Eigen::Vector3d u = w * Eigen::Vector3d::UnitX();
      q(at + chain.phalanx_joint[p]) = std::atan2(u.y(), u.x());
    }
  }
  return q;
}

HandPose forward_kinematics(const HandModel& model, const Eigen::VectorXd& q) {
  if (q.size() != GloveLayout::kJoints)
    throw Error(fmt::format("hand pose: {} joint angles, expected {}", q.size(), GloveLayout::kJoints));
  HandPose pose;
  for (auto& l : pose.links) l = Eigen::Isometry3d::Identity();
  // The D-H frame of every link, to place its sensors.
  std::array<Eigen::Isometry3d, GloveLayout::kImus> dh_frames;
  dh_frames[0] = Eigen::Isometry3d::Identity();
  for (size_t c = 0; c < model.chains.size(); ++c) {
    const Chain& chain = model.chains[c];
    const std::vector<double> zeros(chain.rows.size(), 0.0);
    const auto zero_frames = chain_frames(chain, zeros.data());
    const auto frames = chain_frames(chain, q.data() + joint_offset(c));
    for (size_t p = 0; p < chain.links.size(); ++p) {
      const auto j = static_cast<size_t>(chain.phalanx_joint[p]);
      const auto link = static_cast<size_t>(chain.links[p]);
      dh_frames[link] = frames[j];
      Eigen::Isometry3d reported = Eigen::Isometry3d::Identity();
      reported.linear() = frames[j].linear() * zero_frames[j].linear().transpose();
      reported.translation() = frames[j].translation();
      pose.links[link] = reported;
    }
    pose.fingertips.push_back(frames.back() * Eigen::Vector3d(chain.phalanges.back(), 0, 0));
  }
  for (int s = 0; s < GloveLayout::kForceSensors; ++s) {
    const Eigen::Isometry3d& f = dh_frames[static_cast<size_t>(model.sensor_link[static_cast<size_t>(s)])];
    pose.sensor_position.row(s) = (f * model.sensor_offset[static_cast<size_t>(s)]).transpose();
    pose.sensor_normal.row(s) = (f.linear() * model.sensor_normal[static_cast<size_t>(s)]).transpose();
  }
  return pose;
}

}  // namespace pipeline::glove

namespace pipeline::glove {

Eigen::VectorXd imu_quaternions(const HandModel& model, const Eigen::VectorXd& q, const Eigen::Quaterniond& palm,
                                const std::array<Eigen::Quaterniond, GloveLayout::kImus>& mounts) {
  const HandPose pose = forward_kinematics(model, q);
  Eigen::VectorXd out(4 * GloveLayout::kImus);
  for (int i = 0; i < GloveLayout::kImus; ++i) {
    const Eigen::Quaterniond rel(pose.links[static_cast<size_t>(i)].linear());
    Eigen::Quaterniond g = (palm * rel * mounts[static_cast<size_t>(i)]).normalized();
    if (g.w() < 0) g.coeffs() = -g.coeffs();  // one hemisphere, as the BNO055 reports
    out.segment<4>(4 * i) << g.w(), g.x(), g.y(), g.z();
  }
  return out;
}

}  // namespace pipeline::glove
