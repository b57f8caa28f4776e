#include "contact.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>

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

BarrierContact::BarrierContact(std::vector<ContactVertex> vertices, double dhat)
    : vertices_(std::move(vertices)), dhat_(dhat) {
  if (!(dhat > 0)) throw Error(fmt::format("the contact distance dhat must be positive, got {} m", dhat));
}

double BarrierContact::energy(const Eigen::VectorXd& x) const {
  double e = 0;
  for (const Obstacle& o : obstacles_)
    for (const ContactVertex& c : vertices_) {
      const double d = obstacle_distance(o, x.segment<3>(3 * c.vertex), nullptr);
      if (d <= 0) return std::numeric_limits<double>::infinity();
      if (d < dhat_) e += c.kappa * barrier(d, dhat_);
    }
  return e;
}

void BarrierContact::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (const Obstacle& o : obstacles_)
    for (const ContactVertex& c : vertices_) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, x.segment<3>(3 * c.vertex), &n);
      if (d > 0 && d < dhat_) gradient.segment<3>(3 * c.vertex) += c.kappa * barrier_d1(d, dhat_) * n;
    }
}

void BarrierContact::add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const {
  // Gauss-Newton: b'' n n^T, dropping b' times the level set's curvature, which keeps the
  // block positive semi-definite (b'' > 0 on (0, dhat)).
  for (const Obstacle& o : obstacles_)
    for (const ContactVertex& c : vertices_) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, x.segment<3>(3 * c.vertex), &n);
      if (d > 0 && d < dhat_) system.add_vertex(c.vertex, c.kappa * barrier_d2(d, dhat_) * n * n.transpose());
    }
}

bool BarrierContact::admissible(const Eigen::VectorXd& x) const {
  for (const Obstacle& o : obstacles_)
    for (const ContactVertex& c : vertices_)
      if (!(obstacle_distance(o, x.segment<3>(3 * c.vertex), nullptr) > 0)) return false;
  return true;
}

void BarrierContact::normal_forces(const Eigen::VectorXd& x, std::vector<double>& magnitude,
                                   std::vector<Eigen::Vector3d>& normal) const {
  magnitude.assign(vertices_.size(), 0.0);
  normal.assign(vertices_.size(), Eigen::Vector3d::Zero());
  for (const Obstacle& o : obstacles_)
    for (size_t i = 0; i < vertices_.size(); ++i) {
      Eigen::Vector3d n;
      const double d = obstacle_distance(o, x.segment<3>(3 * vertices_[i].vertex), &n);
      if (!(d > 0 && d < dhat_)) continue;
      const double force = -vertices_[i].kappa * barrier_d1(d, dhat_) * n.norm();
      if (force > magnitude[i]) {
        magnitude[i] = force;
        normal[i] = n.normalized();
      }
    }
}

namespace {

// IPC's smoothed friction: f0 (the potential's profile), f1 = f0' and f1(y) / y.
double f0(double y, double eps) { return y >= eps ? y : -y * y * y / (3 * eps * eps) + y * y / eps + eps / 3; }
double f1_over_y(double y, double eps) { return y >= eps ? 1 / y : -1 / (eps * eps) * y + 2 / eps; }

}  // namespace

double LaggedFriction::energy(const Eigen::VectorXd& x) const {
  double e = 0;
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (x.segment<3>(3 * c.vertex) - c.anchor);
    e += mu_ * c.normal_force * f0(u.norm(), eps_);
  }
  return e;
}

void LaggedFriction::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (x.segment<3>(3 * c.vertex) - c.anchor);
    gradient.segment<3>(3 * c.vertex) += mu_ * c.normal_force * f1_over_y(u.norm(), eps_) * (c.basis * u);
  }
}

void LaggedFriction::add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const {
  // IPC's positive semi-definite form: sticking, mu lambda T [(2/eps - y/eps^2) I - u u^T / (eps^2 y)] T^T;
  // sliding, mu lambda / y T (I - u u^T / y^2) T^T.
  for (const Contact& c : contacts_) {
    const Eigen::Vector2d u = c.basis.transpose() * (x.segment<3>(3 * c.vertex) - c.anchor);
    const double y = u.norm();
    Eigen::Matrix2d H;
    if (y >= eps_) {
      H = (Eigen::Matrix2d::Identity() - u * u.transpose() / (y * y)) / y;
    } else {
      H = (2 / eps_ - y / (eps_ * eps_)) * Eigen::Matrix2d::Identity();
      if (y > 0) H -= u * u.transpose() / (eps_ * eps_ * y);
    }
    system.add_vertex(c.vertex, mu_ * c.normal_force * c.basis * H * c.basis.transpose());
  }
}

}  // namespace pipeline::fem
