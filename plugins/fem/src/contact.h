// Frictional contact of the body's surface vertices against moving rigid level sets.
//
// Normal contact is the IPC log barrier (Li et al. 2020),
//   b(d) = -kappa_v (d - dhat)^2 log(d / dhat)   for 0 < d < dhat,   0 beyond,
// on each vertex's signed distance d to each obstacle, with the level set's gradient as the
// normal. A barrier rather than a penalty because it never lets a vertex through (the line search
// keeps d > 0), its force is smooth (C2) in d, and it is exactly zero outside dhat, so the contact
// set needs no activation logic. kappa_v = E A_v / dhat: the barrier then has, over its own range
// dhat, the stiffness of the material column of cross-section A_v (the vertex's surface area)
// and depth dhat, so neither term dominates the Newton matrix and the equilibrium gap is a
// fraction of dhat; dhat itself bounds the geometric error of the contact.
//
// Friction is IPC's lagged, smoothed Coulomb model: with the normal force lambda_v and tangent
// basis T_v frozen from the previous solution, the dissipative potential
//   D = mu lambda_v f0(|T_v^T (x_v - a_v)|)
// acts on the tangential slip of the vertex relative to the point a_v of the obstacle it touched
// at the start of the step; f0 is C1 with f0'(y) = y (2/eps - y/eps^2) / y below the slip
// threshold eps (static friction as a stiff spring) and f0'(y) = 1 above it (sliding). Re-solving
// with updated lambda, T converges to the Coulomb solution; the tangential force never exceeds
// mu lambda_v.
#pragma once

#include "level_set.h"
#include "static_solver.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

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

struct ContactVertex {
  Eigen::Index vertex = 0;
  double kappa = 0;  // barrier stiffness, N/m
};

// Signed distance of world point p to an obstacle and its world gradient.
double obstacle_distance(const Obstacle& obstacle, const Eigen::Vector3d& p, Eigen::Vector3d* gradient);

class BarrierContact : public Potential {
 public:
  BarrierContact(std::vector<ContactVertex> vertices, double dhat);
  void set_obstacles(std::vector<Obstacle> obstacles) { obstacles_ = std::move(obstacles); }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::vector<ContactVertex>& vertices() const { return vertices_; }
  double dhat() const { return dhat_; }

  double energy(const Eigen::VectorXd& x) const override;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override;
  void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const override;
  bool admissible(const Eigen::VectorXd& x) const override;

  // Per contact vertex (in vertices() order): the normal force magnitude and the unit normal
  // (pointing out of the obstacle) of its strongest contact, 0 and zero vector if none.
  void normal_forces(const Eigen::VectorXd& x, std::vector<double>& magnitude,
                     std::vector<Eigen::Vector3d>& normal) const;

 private:
  std::vector<ContactVertex> vertices_;
  double dhat_;
  std::vector<Obstacle> obstacles_;
};

class LaggedFriction : public Potential {
 public:
  struct Contact {
    Eigen::Index vertex = 0;
    double normal_force = 0;               // lambda, N (lagged)
    Eigen::Matrix<double, 3, 2> basis;     // tangent plane (lagged)
    Eigen::Vector3d anchor;                // where the vertex would be had it stuck to the obstacle
  };
  LaggedFriction(double mu, double slip_threshold) : mu_(mu), eps_(slip_threshold) {}
  void set_contacts(std::vector<Contact> contacts) { contacts_ = std::move(contacts); }
  const std::vector<Contact>& contacts() const { return contacts_; }
  double mu() const { return mu_; }
  double slip_threshold() const { return eps_; }

  double energy(const Eigen::VectorXd& x) const override;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override;
  void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const override;

 private:
  double mu_, eps_;
  std::vector<Contact> contacts_;
};

// An orthonormal basis of the plane orthogonal to unit vector n.
Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& n);

}  // namespace pipeline::fem
