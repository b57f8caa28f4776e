#include "contact.h"

#include "smoothed_friction.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pipeline::fem {

namespace {

// b(d) / kappa and its first two derivatives.
double barrier(double d, double dhat) { return -(d - dhat) * (d - dhat) * std::log(d / dhat); }
double barrier_d1(double d, double dhat) {
  return -2 * (d - dhat) * std::log(d / dhat) - (d - dhat) * (d - dhat) / d;
}
double barrier_d2(double d, double dhat) {
  return -2 * std::log(d / dhat) - 4 * (d - dhat) / d + (d - dhat) * (d - dhat) / (d * d);
}

}  // namespace

double obstacle_distance(const Obstacle& obstacle, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
  const double d = obstacle.level_set->distance(obstacle.pose.inverse_apply(p), gradient);
  if (gradient) *gradient = obstacle.pose.rotation * *gradient;
  return d;
}

Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> T;
  T.col(0) = n.cross(helper).normalized();
  T.col(1) = n.cross(T.col(0));
  return T;
}

Eigen::Vector3d ContactPoint::position(const Eigen::VectorXd& x) const {
  Eigen::Vector3d p = weight(0) * x.segment<3>(3 * vertex[0]);
  for (int k = 1; k < 3; ++k)
    if (weight(k) != 0) p += weight(k) * x.segment<3>(3 * vertex[k]);
  return p;
}

void ContactPoint::scatter(const Eigen::Vector3d& g, Eigen::VectorXd& out) const {
  for (int k = 0; k < 3; ++k)
    if (weight(k) != 0) out.segment<3>(3 * vertex[k]) += weight(k) * g;
}

void ContactPoint::scatter_hessian(const Eigen::Matrix3d& K, SparseSystem& system) const {
  // d x_q / d x_{vertex_k} = weight_k I, so block (k, l) is weight_k weight_l K.
  for (int k = 0; k < 3; ++k) {
    if (weight(k) == 0) continue;
    system.add_vertex(vertex[k], weight(k) * weight(k) * K);
    for (int l = k + 1; l < 3; ++l)
      if (weight(l) != 0) system.add_pair(vertex[k], vertex[l], weight(k) * weight(l) * K);
  }
}

BarrierContact::BarrierContact(std::vector<ContactPoint> points, double dhat)
    : points_(std::move(points)), dhat_(dhat) {
  if (!(dhat > 0)) throw Error(fmt::format("the contact distance dhat must be positive, got {} m", dhat));
}

double BarrierContact::energy(const Eigen::VectorXd& x) const {
  double e = 0;
  for (const Obstacle& o : obstacles_)
    for (const ContactPoint& c : points_) {
      const double d = obstacle_distance(o, c.position(x), nullptr);
      if (d <= 0) return std::numeric_limits<double>::infinity();
      if (d < dhat_) e += c.kappa * barrier(d, dhat_);
    }
  return e;
}

void BarrierContact::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (const Obstacle& o : obstacles_)
    for (const ContactPoint& c : points_) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, c.position(x), &n);
      if (d > 0 && d < dhat_) c.scatter(c.kappa * barrier_d1(d, dhat_) * n, gradient);
    }
}

void BarrierContact::add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const {
  // Gauss-Newton: b'' n n^T, dropping b' times the level set's curvature, which keeps the
  // block positive semi-definite (b'' > 0 on (0, dhat)).
  for (const Obstacle& o : obstacles_)
    for (const ContactPoint& c : points_) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, c.position(x), &n);
      if (d > 0 && d < dhat_) c.scatter_hessian(c.kappa * barrier_d2(d, dhat_) * n * n.transpose(), system);
    }
}

bool BarrierContact::admissible(const Eigen::VectorXd& x) const {
  for (const Obstacle& o : obstacles_)
    for (const ContactPoint& c : points_)
      if (!(obstacle_distance(o, c.position(x), nullptr) > 0)) return false;
  return true;
}

void BarrierContact::normal_forces(const Eigen::VectorXd& x, std::vector<double>& magnitude,
                                   std::vector<Eigen::Vector3d>& normal) const {
  magnitude.assign(points_.size(), 0.0);
  normal.assign(points_.size(), Eigen::Vector3d::Zero());
  for (const Obstacle& o : obstacles_)
    for (size_t i = 0; i < points_.size(); ++i) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, points_[i].position(x), &n);
      if (!(d > 0 && d < dhat_)) continue;
      const double force = -points_[i].kappa * barrier_d1(d, dhat_) * n.norm();
      if (force > magnitude[i]) {
        magnitude[i] = force;
        normal[i] = n.normalized();
      }
    }
}

namespace {

double f0(double y, double eps) { return smoothed_friction_f0(y, eps); }
double f1_over_y(double y, double eps) { return smoothed_friction_f1_over_y(y, eps); }

}  // namespace

double LaggedFriction::energy(const Eigen::VectorXd& x) const {
  double e = 0;
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (c.point.position(x) - c.anchor);
    e += mu_ * c.normal_force * f0(u.norm(), eps_);
  }
  return e;
}

void LaggedFriction::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (c.point.position(x) - c.anchor);
    c.point.scatter(mu_ * c.normal_force * f1_over_y(u.norm(), eps_) * (c.basis * u), gradient);
  }
}

Eigen::VectorXd LaggedFriction::point_forces(const Eigen::VectorXd& x, size_t count) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(count));
  for (const Contact& c : contacts_) {
    if (c.index >= count) throw Error(fmt::format("friction contact of point {} of {}", c.index, count));
    const Eigen::Vector2d u = c.basis.transpose() * (c.point.position(x) - c.anchor);
    f.segment<3>(3 * static_cast<Eigen::Index>(c.index)) -= mu_ * c.normal_force * f1_over_y(u.norm(), eps_) * (c.basis * u);
  }
  return f;
}

void LaggedFriction::add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const {
  // IPC's positive semi-definite form, mu lambda T H(u) T^T.
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (c.point.position(x) - c.anchor);
    const Eigen::Matrix2d H = smoothed_friction_hessian(u, eps_);
    c.point.scatter_hessian(mu_ * c.normal_force * c.basis * H * c.basis.transpose(), system);
  }
}

}  // namespace pipeline::fem
