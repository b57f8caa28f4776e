#include "kinematics.h"

#include <pipe/error.h>
#include <pipe/yaml.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

namespace pipeline::baxter {

ArmDescription read_arm_yaml(const std::filesystem::path& path) {
  const YAML::Node root = io::read_yaml(path);
  auto need = [&](const YAML::Node& node, const std::string& field) {
    if (!node[field]) throw Error(fmt::format("{}: missing field '{}'", path.string(), field));
    return node[field];
  };
  ArmDescription d;
  try {
    d.joint_names = need(root, "arm_joints").as<std::vector<std::string>>();
    if (d.joint_names.size() != 7)
      throw Error(fmt::format("{}: arm_joints has {} names, a Baxter arm has 7", path.string(), d.joint_names.size()));
    const YAML::Node dh = need(root, "dh");
    if (dh.size() != 7) throw Error(fmt::format("{}: dh has {} rows, expected 7", path.string(), dh.size()));
    for (size_t i = 0; i < dh.size(); ++i) {
      DhLink l;
      for (const char* f : {"d", "a", "alpha", "offset"})
        if (!dh[i][f]) throw Error(fmt::format("{}: dh row {} lacks '{}'", path.string(), i, f));
      l.d = dh[i]["d"].as<double>();
      l.a = dh[i]["a"].as<double>();
      l.alpha = dh[i]["alpha"].as<double>();
      l.offset = dh[i]["offset"].as<double>();
      d.dh.push_back(l);
    }
    const YAML::Node limits = need(root, "joint_limits");
    d.lower.resize(7);
    d.upper.resize(7);
    for (int i = 0; i < 7; ++i) {
      const std::string& name = d.joint_names[static_cast<size_t>(i)];
      if (!limits[name]) throw Error(fmt::format("{}: joint_limits lacks joint '{}'", path.string(), name));
      auto lu = limits[name].as<std::vector<double>>();
      if (lu.size() != 2 || !(lu[0] < lu[1]))
        throw Error(fmt::format("{}: joint_limits.{} must be [lower, upper] with lower < upper", path.string(), name));
      d.lower[i] = lu[0];
      d.upper[i] = lu[1];
    }
    auto v = need(root, "joint_velocity_limits").as<std::vector<double>>();
    if (v.size() != 7) throw Error(fmt::format("{}: joint_velocity_limits must have 7 entries", path.string()));
    d.velocity_limits = Eigen::Map<Eigen::VectorXd>(v.data(), 7);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
  d.base_from_arm = baxter_left_mount();
  d.natural_pose = Eigen::VectorXd::Zero(7);
  return d;
}

Eigen::Matrix4d baxter_left_mount() {
  // torso -> left_arm_mount: xyz (0.024645, 0.219645, 0.118588), yaw pi/4; mount -> s0 joint:
  // xyz (0.055695, 0, 0.011038). The DH base frame sits on the s0 axis at the s0 joint origin.
  Eigen::Isometry3d mount = Eigen::Translation3d(0.024645, 0.219645, 0.118588) *
                            Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()) *
                            Eigen::Translation3d(0.055695, 0.0, 0.011038);
  return mount.matrix();
}

ArmModel::ArmModel(ArmDescription description) : d_(std::move(description)) {
  if (d_.dh.size() != 7 || d_.lower.size() != 7 || d_.upper.size() != 7 || d_.velocity_limits.size() != 7 ||
      d_.natural_pose.size() != 7)
    throw Error("arm description: a 7-joint arm needs 7 DH rows, limits, velocity limits and a natural pose");
  base_ = Eigen::Isometry3d(d_.base_from_arm);
}

std::array<Eigen::Isometry3d, 8> ArmModel::frames(const Joints& q) const {
  std::array<Eigen::Isometry3d, 8> f;
  f[0] = base_;
  for (int i = 0; i < 7; ++i) {
    const DhLink& l = d_.dh[static_cast<size_t>(i)];
    const double theta = q[i] + l.offset;
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
    a.linear() = (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    a.translation() = Eigen::Vector3d(l.a * std::cos(theta), l.a * std::sin(theta), l.d);
    f[static_cast<size_t>(i) + 1] = f[static_cast<size_t>(i)] * a;
  }
  return f;
}

Eigen::Isometry3d ArmModel::flange(const Joints& q) const { return frames(q)[7]; }

Eigen::Isometry3d ArmModel::tool(const Joints& q) const {
  return flange(q) * Eigen::Translation3d(0, 0, d_.tool_offset);
}

Jacobian ArmModel::jacobian(const Joints& q) const {
  const auto f = frames(q);
  const Eigen::Vector3d p = (f[7] * Eigen::Translation3d(0, 0, d_.tool_offset)).translation();
  Jacobian j;
  for (int i = 0; i < 7; ++i) {
    // Joint i+1 turns about the z axis of frame i.
    const Eigen::Vector3d z = f[static_cast<size_t>(i)].linear().col(2);
    const Eigen::Vector3d o = f[static_cast<size_t>(i)].translation();
    j.block<3, 1>(0, i) = z.cross(p - o);
    j.block<3, 1>(3, i) = z;
  }
  return j;
}

int ArmModel::violated_joint(const Joints& q, double margin) const {
  for (int i = 0; i < 7; ++i)
    if (q[i] < d_.lower[i] + margin || q[i] > d_.upper[i] - margin) return i;
  return -1;
}

bool ArmModel::within_limits(const Joints& q, double margin) const { return violated_joint(q, margin) < 0; }

Joints ArmModel::clamp(const Joints& q) const {
  return q.cwiseMax(Joints(d_.lower)).cwiseMin(Joints(d_.upper));
}

}  // namespace pipeline::baxter
