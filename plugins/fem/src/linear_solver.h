// The sparse direct solver of the Newton systems: CHOLMOD's supernodal Cholesky (SuiteSparse,
// whose dense kernels run on the BLAS the system provides: OpenBLAS on Debian when installed).
// The symbolic analysis (fill-reducing ordering) is done once per sparsity pattern.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace pipeline::fem {

class LinearSolver {
 public:
  LinearSolver();
  ~LinearSolver();
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;

  // Factorises the symmetric matrix given by its lower triangle. A matrix that is only positive
  // semi-definite (a body free to move rigidly) is regularised by a small diagonal shift, growing
  // until the factorisation succeeds; throws pipeline::Error if it never does.
  void factorize(const Eigen::SparseMatrix<double>& lower);
  // Factorises without any shift; false if the matrix is not positive definite.
  bool try_factorize(const Eigen::SparseMatrix<double>& lower);
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  bool has_factor() const;

  // Conjugate gradients on the matrix given by its lower triangle (a later Newton matrix of the
  // same pattern), preconditioned by the last factorisation, from zero until the residual is at
  // most `tolerance` |rhs|: a few triangular solves instead of a new factorisation while the matrix
  // has changed little. False, leaving `x` unspecified, when it is not reached within
  // `max_iterations` or the matrix shows a direction of non-positive curvature; `iterations` says
  // how many were made either way.
  bool preconditioned_cg(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& rhs, double tolerance,
                         int max_iterations, Eigen::VectorXd& x, int& iterations) const;
  // The diagonal shift the last factorisation needed (0 for a positive definite matrix).
  double shift() const { return shift_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double shift_ = 0;
};

}  // namespace pipeline::fem
