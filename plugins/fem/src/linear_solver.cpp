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

}  // namespace pipeline::fem
