// Quasi-static equilibrium of an elastic body, div P = f_ext (mirroring paper, eq. 10), as the
// minimum of the total potential energy
//   E(x) = elastic energy(x) - f_ext . x + sum of extra potentials(x)   (contact, friction)
// over the free degrees of freedom, by Newton's method: PSD-projected analytic Hessians, a sparse
// Cholesky factorisation, and a backtracking line search that never accepts an inverted element
// or an inadmissible contact state. Prescribed (Dirichlet) values are reached along the Newton
// steps themselves: a step moves the prescribed dofs towards their targets and the free dofs by
// the linearised response, so one large boundary displacement needs no load stepping unless an
// element would invert.
#pragma once

#include "elastic_body.h"
#include "linear_solver.h"
#include "sparse_system.h"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pipeline::fem {

// An energy term added to the elastic one (contact barrier, friction dissipation).
class Potential {
 public:
  virtual ~Potential() = default;
  virtual double energy(const Eigen::VectorXd& x) const = 0;
  virtual void add_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const = 0;
  // Adds a positive semi-definite approximation of the Hessian.
  virtual void add_hessian(const Eigen::VectorXd& x, SparseSystem& system) const = 0;
  // Whether x is in the term's domain (e.g. no vertex inside an obstacle).
  virtual bool admissible(const Eigen::VectorXd& /*x*/) const { return true; }
};

struct NewtonOptions {
  // Converged when |residual on free dofs| <= relative_tolerance * force scale, the force scale
  // being the largest of |f_ext|, |reactions| and |forces of the extra potentials|.
  double relative_tolerance = 1e-9;
  int max_iterations = 50;
  int max_halvings = 40;
  double armijo = 1e-4;
  // Conjugate-gradient iterations a Newton step may take on the new matrix, preconditioned by the
  // last factorisation, before it factorises the new matrix instead (0: factorise every step).
  // Each solves as accurately as Newton's progress asks (Eisenstat and Walker's forcing term),
  // so the converged state meets the same tolerance either way.
  int krylov_iterations = 20;
  std::function<void()> check_cancelled;  // called once per iteration when set
};

struct NewtonIteration {
  double residual = 0;     // Euclidean norm of the gradient on the free dofs, N
  double force_scale = 0;  // N
  double step = 0;         // accepted line-search fraction
  bool projected = false;  // whether the step used PSD-projected element tangents
  bool factorised = false; // whether the step factorised its matrix (else conjugate gradients solved it)
  int cg_iterations = 0;   // conjugate-gradient iterations tried, successful or not
  double energy = 0;       // J, at the start of the iteration
  double assembly_seconds = 0, factor_seconds = 0, solve_seconds = 0, line_search_seconds = 0;
};

struct NewtonReport {
  std::vector<NewtonIteration> iterations;  // the last entry is the converged state (step 0)
  double residual = 0, force_scale = 0, seconds = 0;
  int newton_steps() const { return static_cast<int>(iterations.size()) - 1; }
  // "r0 r1 ..." relative residuals, for messages; shortened line-search steps in parentheses.
  std::string history() const;
};

class StaticSolver {
 public:
  explicit StaticSolver(const ElasticBody& body);

  const ElasticBody& body() const { return body_; }
  // Dead loads (gravity, tractions), one entry per dof, N.
  void set_external_force(Eigen::VectorXd f);
  const Eigen::VectorXd& external_force() const { return f_ext_; }
  // Prescribes dof d (3 v + axis) to reach `value` (m). Changing which dofs are prescribed
  // rebuilds the sparsity pattern at the next solve; changing values does not.
  void prescribe(Eigen::Index dof, double value);
  void release_all();
  const std::map<Eigen::Index, double>& prescribed() const { return prescribed_; }
  void set_potentials(std::vector<const Potential*> potentials) { potentials_ = std::move(potentials); }

  // Moves x (admissible on entry) to equilibrium with every prescribed dof at its value. Throws
  // pipeline::Error carrying the residual history if it does not converge within the cap.
  NewtonReport solve(Eigen::VectorXd& x, const NewtonOptions& options);

  double energy(const Eigen::VectorXd& x) const;
  // dE/dx on all dofs; on a prescribed dof it is the force the support exerts on the body.
  Eigen::VectorXd gradient(const Eigen::VectorXd& x) const;
  bool admissible(const Eigen::VectorXd& x) const;

 private:
  void ensure_system();

  const ElasticBody& body_;
  Eigen::VectorXd f_ext_;
  std::map<Eigen::Index, double> prescribed_;
  std::vector<const Potential*> potentials_;
  std::unique_ptr<SparseSystem> system_;
  std::vector<int> system_free_index_;
  LinearSolver linear_solver_;
};

}  // namespace pipeline::fem
