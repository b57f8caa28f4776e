#include "lid_mount.h"

#include "smoothed_friction.h"
#include "sparse_system.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>

namespace pipeline::fem {

LidMount::LidMount(const TetMesh& mesh, const std::vector<Eigen::Index>& base_faces, const Eigen::Vector2d& axis,
                   const LidMechanism& mechanism, const LidMountOptions& options)
    : axis_(axis), mechanism_(mechanism), options_(options) {
  if (!(mechanism.stiffness > 0)) throw Error(fmt::format("lid_stiffness must be positive, got {} N/m", mechanism.stiffness));
  if (!(mechanism.travel > 0)) throw Error(fmt::format("lid_travel must be positive, got {} m", mechanism.travel));
  if (!(mechanism.thread_torque >= 0)) throw Error(fmt::format("thread_torque must be >= 0, got {} N m", mechanism.thread_torque));
  if (!(options.stop_stiffness > 0)) throw Error("the lid mount's stop stiffness must be positive");
  if (!(options.slip_threshold > 0)) throw Error("the lid mount's slip threshold must be positive");
  if (!(options.preload >= 0)) throw Error(fmt::format("the lid spring's preload must be >= 0, got {} N", options.preload));
  std::map<Eigen::Index, double> area;
  for (Eigen::Index f : base_faces) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.boundary_faces(f, 0)), b = mesh.vertices.row(mesh.boundary_faces(f, 1)),
                          c = mesh.vertices.row(mesh.boundary_faces(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6;
    for (int k = 0; k < 3; ++k) area[mesh.boundary_faces(f, k)] += third;
  }
  double lever = 0;  // sum of A_v rho_v
  for (const auto& [v, a] : area) {
    Support s;
    s.vertex = v;
    s.area = a;
    s.rest_z = mesh.vertices(v, 2);
    s.radius = (Eigen::Vector2d(mesh.vertices(v, 0), mesh.vertices(v, 1)) - axis).norm();
    s.rest_xy = Eigen::Vector2d(mesh.vertices(v, 0), mesh.vertices(v, 1));
    area_ += a;
    lever += a * s.radius;
    supports_.push_back(s);
  }
  if (supports_.size() < 3 || !(area_ > 0) || !(lever > 0))
    throw Error(fmt::format("mesh '{}': the lid's base ({} faces) has no area to rest on its spring", mesh.name,
                            base_faces.size()));
  for (Support& s : supports_) s.capacity = mechanism.thread_torque * s.area / lever;
}

double LidMount::energy(const Eigen::VectorXd& x) const {
  const double k = mechanism_.stiffness / area_, p = options_.preload / area_, stop = options_.stop_stiffness;
  double e = 0;
  for (const Support& s : supports_) {
    const double u = x(3 * s.vertex + 2) - s.rest_z;
    const double above = std::max(0.0, u), below = std::max(0.0, -mechanism_.travel - u);
    const double rho = (x.segment<2>(3 * s.vertex) - axis_).norm();
    e += s.area * (k * u * u / 2 - p * u + stop / 2 * (above * above + below * below + (rho - s.radius) * (rho - s.radius)));
    e += s.capacity * smoothed_friction_f0((x.segment<2>(3 * s.vertex) - s.rest_xy).norm(), options_.slip_threshold);
  }
  return e;
}

Eigen::Vector3d LidMount::force_on(const Support& s, const Eigen::VectorXd& x, Eigen::Matrix3d* hessian) const {
  const double k = mechanism_.stiffness / area_, p = options_.preload / area_, stop = options_.stop_stiffness;
  const double eps = options_.slip_threshold;
  const double u = x(3 * s.vertex + 2) - s.rest_z;
  const bool above = u > 0, below = u < -mechanism_.travel;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // dE/dx of this vertex
  g.z() = s.area * (k * u - p + stop * (above ? u : 0.0) - stop * (below ? -mechanism_.travel - u : 0.0));
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  // Radial: s A (rho - rho0) e_r, its Hessian s A [e_r e_r^T + (rho - rho0) / rho (I - e_r e_r^T)],
  // the second term dropped where negative (pulled in), which keeps the block PSD.
  const Eigen::Vector2d r = x.segment<2>(3 * s.vertex) - axis_;
  const double rho = r.norm();
  if (rho > 1e-12 * std::max(1.0, s.radius)) {
    const Eigen::Vector2d er = r / rho;
    g.head<2>() += stop * s.area * (rho - s.radius) * er;
    H += stop * s.area * (er * er.transpose() + std::max(0.0, (rho - s.radius) / rho) * (Eigen::Matrix2d::Identity() - er * er.transpose()));
  } else {
    // On the axis: rho^2 / 2 if the vertex rests there, and the radial direction is any.
    g.head<2>() += stop * s.area * r;
    H += stop * s.area * Eigen::Matrix2d::Identity();
  }
  // The thread's smoothed Coulomb friction, with IPC's PSD Hessian (as LaggedFriction's).
  const Eigen::Vector2d slip = x.segment<2>(3 * s.vertex) - s.rest_xy;
  const double y = slip.norm();
  g.head<2>() += s.capacity * smoothed_friction_f1_over_y(y, eps) * slip;
  if (hessian) {
    H += s.capacity * smoothed_friction_hessian(slip, eps);
    hessian->setZero();
    hessian->topLeftCorner<2, 2>() = H;
    (*hessian)(2, 2) = s.area * (k + (above ? stop : 0.0) + (below ? stop : 0.0));
  }
  return -g;
}

void LidMount::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (const Support& s : supports_) gradient.segment<3>(3 * s.vertex) -= force_on(s, x, nullptr);
}

void LidMount::add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const {
  Eigen::Matrix3d K;
  for (const Support& s : supports_) {
    force_on(s, x, &K);
    system.add_vertex(s.vertex, K);
  }
}

LidMount::Reaction LidMount::reaction(const Eigen::VectorXd& x) const {
  Reaction r;
  for (const Support& s : supports_) {
    const Eigen::Vector3d f = force_on(s, x, nullptr);
    r.force += f;
    const Eigen::Vector2d arm = x.segment<2>(3 * s.vertex) - axis_;
    r.torque += arm.x() * f.y() - arm.y() * f.x();
    r.drop -= s.area * (x(3 * s.vertex + 2) - s.rest_z);
  }
  r.drop /= area_;
  return r;
}

}  // namespace pipeline::fem
