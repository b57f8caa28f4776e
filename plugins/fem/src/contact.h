// Frictional contact of the body's surface against moving rigid level sets, at contact points
// spread over the surface triangles (contact_points.h): a point is a fixed barycentric
// combination of a triangle's corners, so its force goes to them by those weights, and an
// obstacle's edge or corner pressing into a face between vertices is felt there.
//
// Normal contact is the IPC log barrier (Li et al. 2020),
//   b(d) = -kappa_q (d - dhat)^2 log(d / dhat)   for 0 < d < dhat,   0 beyond,
// on each point's signed distance d to each obstacle, with the level set's gradient as the
// normal. A barrier rather than a penalty because it never lets a point through (the line search
// keeps d > 0), its force is smooth (C2) in d, and it is exactly zero outside dhat, so the contact
// set needs no activation logic. kappa_q = E A_q / dhat: the barrier then has, over its own range
// dhat, the stiffness of the material column of cross-section A_q (the point's share of the area)
// and depth dhat, so neither term dominates the Newton matrix and the equilibrium gap is a
// fraction of dhat; dhat itself bounds the geometric error of the contact.
//
// Friction is IPC's lagged, smoothed Coulomb model: with the normal force lambda_q and tangent
// basis T_q frozen from the previous solution, the dissipative potential
//   D = mu lambda_q f0(|T_q^T (x_q - a_q)|)
// acts on the tangential slip of the point relative to the point a_v of the obstacle it touched
// at the start of the step; f0 is C1 with f0'(y) = y (2/eps - y/eps^2) / y below the slip
// threshold eps (static friction as a stiff spring) and f0'(y) = 1 above it (sliding). Re-solving
// with updated lambda, T converges to the Coulomb solution; the tangential force never exceeds
// mu lambda_q.
#pragma once

#include "level_set.h"
#include "static_solver.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace pipeline::fem {

// world <- obstacle frame
struct RigidPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Eigen::Vector3d inverse_apply(const Eigen::Vector3d& p) const { return rotation.transpose() * (p - translation); }
};

struct Obstacle {
  const LevelSet* level_set = nullptr;
  RigidPose pose;
};

// x_q = sum_k weight_k x_{vertex_k}; a point at a vertex has weight (1, 0, 0).
struct ContactPoint {
  std::array<Eigen::Index, 3> vertex{};
  Eigen::Vector3d weight = Eigen::Vector3d::Zero();
  double kappa = 0;  // barrier stiffness, N/m
  Eigen::Vector3d position(const Eigen::VectorXd& x) const;
  // Adds force-like vector g at the point to its vertices' entries of `out` (3 per vertex).
  void scatter(const Eigen::Vector3d& g, Eigen::VectorXd& out) const;
  // Adds the Hessian block K of the point's position to its vertices' blocks.
  void scatter_hessian(const Eigen::Matrix3d& K, SparseSystem& system) const;
};

// Signed distance of world point p to an obstacle and its world gradient.
double obstacle_distance(const Obstacle& obstacle, const Eigen::Vector3d& p, Eigen::Vector3d* gradient);

class BarrierContact : public Potential {
 public:
  BarrierContact(std::vector<ContactPoint> points, double dhat);
  void set_obstacles(std::vector<Obstacle> obstacles) { obstacles_ = std::move(obstacles); }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::vector<ContactPoint>& points() const { return points_; }
  double dhat() const { return dhat_; }

  double energy(const Eigen::VectorXd& x) const override;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override;
  void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const override;
  bool admissible(const Eigen::VectorXd& x) const override;

  // Per contact point (in points() order): the normal force magnitude and the unit normal
  // (pointing out of the obstacle) of its strongest contact, 0 and zero vector if none.
  void normal_forces(const Eigen::VectorXd& x, std::vector<double>& magnitude,
                     std::vector<Eigen::Vector3d>& normal) const;

 private:
  std::vector<ContactPoint> points_;
  double dhat_;
  std::vector<Obstacle> obstacles_;
};

class LaggedFriction : public Potential {
 public:
  struct Contact {
    size_t index = 0;                      // of the point in the barrier's points()
    size_t obstacle = 0;
    ContactPoint point;
    double normal_force = 0;               // lambda, N (lagged)
    Eigen::Matrix<double, 3, 2> basis;     // tangent plane (lagged)
    Eigen::Vector3d anchor;                // where the point would be had it stuck to the obstacle
  };
  LaggedFriction(double mu, double slip_threshold) : mu_(mu), eps_(slip_threshold) {}
  void set_contacts(std::vector<Contact> contacts) { contacts_ = std::move(contacts); }
  const std::vector<Contact>& contacts() const { return contacts_; }
  double mu() const { return mu_; }
  double slip_threshold() const { return eps_; }

  double energy(const Eigen::VectorXd& x) const override;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override;
  void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const override;
  // The friction force on each contact point (summed over obstacles), 3 per point of `count`.
  Eigen::VectorXd point_forces(const Eigen::VectorXd& x, size_t count) const;

 private:
  double mu_, eps_;
  std::vector<Contact> contacts_;
};

// An orthonormal basis of the plane orthogonal to unit vector n.
Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& n);

}  // namespace pipeline::fem
