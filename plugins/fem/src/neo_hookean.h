// The compressible Neo-Hookean solid of the mirroring paper (eq. 9),
//   W(F) = mu/2 (tr(F^T F) - 3) - mu log J + lambda/2 (log J)^2,   J = det F,
//   P(F) = mu (F - F^{-T}) + lambda log(J) F^{-T},
// with its exact stress derivative dP/dF (Bonet and Wood 1997, ch. 5). Matrices of F-derivatives
// use the column-major vec(F): entry (i, j) of F is index i + 3 j.
#pragma once

#include <Eigen/Core>

namespace pipeline::fem {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

struct NeoHookean {
  double mu = 0;      // shear modulus, Pa
  double lambda = 0;  // first Lame parameter, Pa

  // From Young's modulus E (Pa) and Poisson's ratio nu; throws pipeline::Error outside E > 0,
  // -1 < nu < 0.5.
  static NeoHookean from_young_poisson(double E, double nu);
  // Throws pipeline::Error unless mu > 0 and lambda > -2 mu / 3 (positive bulk modulus).
  static NeoHookean from_lame(double mu, double lambda);

  // +infinity when J <= 0: an inverted element has no admissible energy.
  double energy_density(const Eigen::Matrix3d& F) const;
  Eigen::Matrix3d first_piola(const Eigen::Matrix3d& F) const;
  // dvec(P)/dvec(F), symmetric; not necessarily positive definite far from F = I.
  Matrix9d stress_derivative(const Eigen::Matrix3d& F) const;
};

// Replaces a symmetric matrix by its nearest positive semi-definite one (negative eigenvalues
// set to zero). Most elements are already positive definite, which a Cholesky attempt detects
// at a fraction of the cost of the eigen-decomposition.
void project_to_psd(Matrix9d& H);

}  // namespace pipeline::fem
