#include "linear_solver.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/CholmodSupport>

namespace pipeline::fem {

struct LinearSolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  bool analysed = false;
  Eigen::Index rows = -1;
  Eigen::Index nonzeros = -1;
};

LinearSolver::LinearSolver() : impl_(std::make_unique<Impl>()) {
  // A failed factorisation is an expected answer (the exact Hessian is indefinite); report it
  // through info(), not on stderr.
  impl_->llt.cholmod().print = 0;
}
LinearSolver::~LinearSolver() = default;

bool LinearSolver::try_factorize(const Eigen::SparseMatrix<double>& lower) {
  if (!impl_->analysed || impl_->rows != lower.rows() || impl_->nonzeros != lower.nonZeros()) {
    impl_->llt.analyzePattern(lower);
    impl_->analysed = true;
    impl_->rows = lower.rows();
    impl_->nonzeros = lower.nonZeros();
  }
  shift_ = 0;
  impl_->llt.setShift(0);
  impl_->llt.factorize(lower);
  return impl_->llt.info() == Eigen::Success;
}

void LinearSolver::factorize(const Eigen::SparseMatrix<double>& lower) {
  if (try_factorize(lower)) return;
  const double scale = lower.diagonal().cwiseAbs().maxCoeff();
  for (double relative = 1e-10; relative <= 1e-2; relative *= 100) {
    shift_ = relative * scale;
    impl_->llt.setShift(shift_);
    impl_->llt.factorize(lower);
    if (impl_->llt.info() == Eigen::Success) return;
  }
  throw Error(fmt::format("the Newton matrix ({} equations) could not be factorised even with a diagonal shift of "
                          "{:.3g}: the problem is singular",
                          lower.rows(), shift_));
}

Eigen::VectorXd LinearSolver::solve(const Eigen::VectorXd& rhs) const { return impl_->llt.solve(rhs); }

bool LinearSolver::has_factor() const { return impl_->analysed && impl_->llt.info() == Eigen::Success; }

bool LinearSolver::preconditioned_cg(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& rhs, double tolerance,
                                     int max_iterations, Eigen::VectorXd& x, int& iterations) const {
  iterations = 0;
  if (!has_factor() || lower.rows() != impl_->rows || lower.nonZeros() != impl_->nonzeros) return false;
  const auto matrix = lower.selfadjointView<Eigen::Lower>();
  const double goal = tolerance * rhs.norm();
  x = Eigen::VectorXd::Zero(rhs.size());
  Eigen::VectorXd r = rhs;
  if (r.norm() <= goal) return true;
  Eigen::VectorXd z = solve(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  Eigen::VectorXd q(rhs.size());
  while (iterations < max_iterations) {
    ++iterations;
    q.noalias() = matrix * p;
    const double curvature = p.dot(q);
    if (!(curvature > 0)) return false;
    const double alpha = rz / curvature;
    x += alpha * p;
    r -= alpha * q;
    if (r.norm() <= goal) return true;
    z = solve(r);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return false;
}

}  // namespace pipeline::fem
