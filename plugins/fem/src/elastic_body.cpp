#include "elastic_body.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace pipeline::fem {

namespace {

Eigen::Matrix3d edge_matrix(const Eigen::VectorXd& x, const Eigen::Matrix<int, 1, 4>& tet) {
  Eigen::Matrix3d D;
  const Eigen::Vector3d x0 = x.segment<3>(3 * tet(0));
  for (int k = 0; k < 3; ++k) D.col(k) = x.segment<3>(3 * tet(k + 1)) - x0;
  return D;
}

}  // namespace

ElasticBody::ElasticBody(const TetMesh& mesh, NeoHookean material)
    : vertex_count_(mesh.vertices.rows()), tets_(mesh.tets), material_(material) {
  if (tets_.rows() == 0) throw Error(fmt::format("mesh '{}' has no tetrahedra", mesh.name));
  rest_.resize(3 * vertex_count_);
  for (Eigen::Index v = 0; v < vertex_count_; ++v) rest_.segment<3>(3 * v) = mesh.vertices.row(v).transpose();
  shape_gradients_.resize(static_cast<size_t>(tets_.rows()));
  volume_.resize(static_cast<size_t>(tets_.rows()));
  for (Eigen::Index t = 0; t < tets_.rows(); ++t) {
    const Eigen::Matrix3d Dm = edge_matrix(rest_, tets_.row(t));
    const double six_v = Dm.determinant();
    if (!(six_v > 0))
      throw Error(fmt::format("mesh '{}': tetrahedron {} is {} at rest (6V = {:.3g})", mesh.name, t,
                              six_v < 0 ? "inverted" : "degenerate", six_v));
    // F = Ds Dm^{-1}: vertex k+1 contributes row k of Dm^{-1}; vertex 0 minus their sum.
    const Eigen::Matrix3d B = Dm.inverse();
    auto& g = shape_gradients_[static_cast<size_t>(t)];
    g.bottomRows<3>() = B;
    g.row(0) = -B.colwise().sum();
    volume_[static_cast<size_t>(t)] = six_v / 6;
  }
}

Eigen::VectorXd ElasticBody::vertex_volumes() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(vertex_count_);
  for (Eigen::Index t = 0; t < tets_.rows(); ++t)
    for (int k = 0; k < 4; ++k) v(tets_(t, k)) += volume_[static_cast<size_t>(t)] / 4;
  return v;
}

Eigen::Matrix3d ElasticBody::deformation_gradient(const Eigen::VectorXd& x, Eigen::Index t) const {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  const auto& g = shape_gradients_[static_cast<size_t>(t)];
  for (int a = 0; a < 4; ++a) F += x.segment<3>(3 * tets_(t, a)) * g.row(a);
  return F;
}

double ElasticBody::energy(const Eigen::VectorXd& x) const {
  double e = 0;
  for (Eigen::Index t = 0; t < tets_.rows(); ++t) {
    const double w = material_.energy_density(deformation_gradient(x, t));
    if (!std::isfinite(w)) return std::numeric_limits<double>::infinity();
    e += volume_[static_cast<size_t>(t)] * w;
  }
  return e;
}

void ElasticBody::add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  for (Eigen::Index t = 0; t < tets_.rows(); ++t) {
    const Eigen::Matrix3d P = material_.first_piola(deformation_gradient(x, t));
    const auto& g = shape_gradients_[static_cast<size_t>(t)];
    const double V = volume_[static_cast<size_t>(t)];
    for (int a = 0; a < 4; ++a) gradient.segment<3>(3 * tets_(t, a)) += V * P * g.row(a).transpose();
  }
}

Matrix12d ElasticBody::element_hessian(const Eigen::VectorXd& x, Eigen::Index t, bool project) const {
  Matrix9d H = material_.stress_derivative(deformation_gradient(x, t));
  if (project) project_to_psd(H);
  // dvec(F)/dx: entry (i + 3 j, 3 a + k) = delta_ik g_a(j).
  const auto& g = shape_gradients_[static_cast<size_t>(t)];
  Eigen::Matrix<double, 9, 12> dFdx = Eigen::Matrix<double, 9, 12>::Zero();
  for (int a = 0; a < 4; ++a)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) dFdx(i + 3 * j, 3 * a + i) = g(a, j);
  return volume_[static_cast<size_t>(t)] * (dFdx.transpose() * H * dFdx);
}

bool ElasticBody::admissible(const Eigen::VectorXd& x) const {
  for (Eigen::Index t = 0; t < tets_.rows(); ++t)
    if (!(deformation_gradient(x, t).determinant() > 0)) return false;
  return true;
}

double ElasticBody::min_volume_ratio(const Eigen::VectorXd& x) const {
  double m = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < tets_.rows(); ++t) m = std::min(m, deformation_gradient(x, t).determinant());
  return m;
}

}  // namespace pipeline::fem
