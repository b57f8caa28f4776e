#include "neo_hookean.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace pipeline::fem {

NeoHookean NeoHookean::from_young_poisson(double E, double nu) {
  if (!(E > 0)) throw Error(fmt::format("Young's modulus must be positive, got {} Pa", E));
  if (!(nu > -1 && nu < 0.5)) throw Error(fmt::format("Poisson's ratio must lie in (-1, 0.5), got {}", nu));
  return {E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))};
}

NeoHookean NeoHookean::from_lame(double mu, double lambda) {
  if (!(mu > 0)) throw Error(fmt::format("shear modulus mu must be positive, got {} Pa", mu));
  if (!(lambda > -2 * mu / 3))
    throw Error(fmt::format("lambda {} Pa gives a non-positive bulk modulus (need lambda > -2 mu / 3)", lambda));
  return {mu, lambda};
}

double NeoHookean::energy_density(const Eigen::Matrix3d& F) const {
  const double J = F.determinant();
  if (!(J > 0)) return std::numeric_limits<double>::infinity();
  const double logJ = std::log(J);
  return 0.5 * mu * (F.squaredNorm() - 3) - mu * logJ + 0.5 * lambda * logJ * logJ;
}

Eigen::Matrix3d NeoHookean::first_piola(const Eigen::Matrix3d& F) const {
  const double J = F.determinant();
  const Eigen::Matrix3d G = F.inverse().transpose();
  return mu * (F - G) + lambda * std::log(J) * G;
}

Matrix9d NeoHookean::stress_derivative(const Eigen::Matrix3d& F) const {
  // dP_ij/dF_kl = mu d_ik d_jl + lambda G_ij G_kl - (lambda log J - mu) G_il G_kj, G = F^{-T}.
  const double J = F.determinant();
  const Eigen::Matrix3d G = F.inverse().transpose();
  const double c = lambda * std::log(J) - mu;
  Matrix9d H;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      for (int l = 0; l < 3; ++l)
        for (int k = 0; k < 3; ++k)
          H(i + 3 * j, k + 3 * l) = (i == k && j == l ? mu : 0.0) + lambda * G(i, j) * G(k, l) - c * G(i, l) * G(k, j);
  return H;
}

void project_to_psd(Matrix9d& H) {
  // The tangent is singular on infinitesimal rotations even when it is positive semi-definite,
  // so the cheap test is a Cholesky factorisation of a slightly shifted copy.
  const double shift = 1e-10 * H.diagonal().cwiseAbs().maxCoeff();
  Eigen::LLT<Matrix9d> llt(H + shift * Matrix9d::Identity());
  if (llt.info() == Eigen::Success) return;
  Eigen::SelfAdjointEigenSolver<Matrix9d> eig(H);
  Eigen::Matrix<double, 9, 1> values = eig.eigenvalues().cwiseMax(0.0);
  H = eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace pipeline::fem
