// A Neo-Hookean body discretised by linear tetrahedra: the rest-shape data of each element and
// the elastic energy, forces and stiffness as functions of the deformed vertex positions x
// (stacked x0 y0 z0 x1 ...).
#pragma once

#include "neo_hookean.h"

#include <pipe/vocab/tet_mesh.h>

#include <Eigen/Core>

#include <vector>

namespace pipeline::fem {

using Matrix12d = Eigen::Matrix<double, 12, 12>;

class ElasticBody {
 public:
  // Throws pipeline::Error on a degenerate or inverted rest element.
  ElasticBody(const TetMesh& mesh, NeoHookean material);

  Eigen::Index vertex_count() const { return vertex_count_; }
  Eigen::Index tet_count() const { return tets_.rows(); }
  const Eigen::MatrixX4i& tets() const { return tets_; }
  const NeoHookean& material() const { return material_; }
  const Eigen::VectorXd& rest_positions() const { return rest_; }
  double rest_volume(Eigen::Index t) const { return volume_[static_cast<size_t>(t)]; }
  // Each vertex's share (a quarter of each adjacent tet) of the rest volume, m^3.
  Eigen::VectorXd vertex_volumes() const;

  Eigen::Matrix3d deformation_gradient(const Eigen::VectorXd& x, Eigen::Index t) const;
  // +infinity when an element is inverted.
  double energy(const Eigen::VectorXd& x) const;
  void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const;
  // The element's 12x12 stiffness; with `project`, from the positive semi-definite projection of
  // dP/dF, so that the assembled matrix is positive semi-definite whatever the state.
  Matrix12d element_hessian(const Eigen::VectorXd& x, Eigen::Index t, bool project) const;
  // Whether every element has J > 0 at x.
  bool admissible(const Eigen::VectorXd& x) const;
  double min_volume_ratio(const Eigen::VectorXd& x) const;

 private:
  Eigen::Index vertex_count_;
  Eigen::MatrixX4i tets_;
  NeoHookean material_;
  Eigen::VectorXd rest_;
  // Rest gradients of the four shape functions of each tet (rows = vertices), and its volume.
  std::vector<Eigen::Matrix<double, 4, 3>> shape_gradients_;
  std::vector<double> volume_;
};

}  // namespace pipeline::fem
