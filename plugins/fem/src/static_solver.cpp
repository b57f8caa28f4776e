#include "static_solver.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace pipeline::fem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// How accurately conjugate gradients solve this step: Eisenstat and Walker's second choice
// (0.9 times the square of the last step's residual reduction, at most 0.1), but never beyond a
// tenth of what the stopping tolerance asks of this residual.
double forcing_term(const NewtonReport& report, const NewtonIteration& it, const NewtonOptions& options) {
  double forcing = 0.1;
  if (!report.iterations.empty() && report.iterations.back().residual > 0) {
    const double reduction = it.residual / report.iterations.back().residual;
    forcing = std::min(forcing, 0.9 * reduction * reduction);
  }
  if (it.residual > 0) forcing = std::max(forcing, 0.1 * options.relative_tolerance * it.force_scale / it.residual);
  return std::min(forcing, 0.1);
}

}  // namespace

std::string NewtonReport::history() const {
  std::string s;
  for (const auto& it : iterations) {
    s += fmt::format("{}{:.3e}", s.empty() ? "" : " ", it.force_scale > 0 ? it.residual / it.force_scale : it.residual);
    if (it.step > 0 && it.step < 1) s += fmt::format(" (step {:g})", it.step);
  }
  return s;
}

StaticSolver::StaticSolver(const ElasticBody& body)
    : body_(body), f_ext_(Eigen::VectorXd::Zero(3 * body.vertex_count())) {}

void StaticSolver::set_external_force(Eigen::VectorXd f) {
  if (f.size() != 3 * body_.vertex_count())
    throw Error(fmt::format("external force has {} entries, expected {}", f.size(), 3 * body_.vertex_count()));
  f_ext_ = std::move(f);
}

void StaticSolver::prescribe(Eigen::Index dof, double value) {
  if (dof < 0 || dof >= 3 * body_.vertex_count())
    throw Error(fmt::format("prescribed dof {} is outside 0..{}", dof, 3 * body_.vertex_count() - 1));
  prescribed_[dof] = value;
}

void StaticSolver::release_all() { prescribed_.clear(); }

double StaticSolver::energy(const Eigen::VectorXd& x) const {
  double e = body_.energy(x);
  if (!std::isfinite(e)) return e;
  e -= f_ext_.dot(x);
  for (const Potential* p : potentials_) e += p->energy(x);
  return e;
}

Eigen::VectorXd StaticSolver::gradient(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g = -f_ext_;
  body_.add_gradient(x, g);
  for (const Potential* p : potentials_) p->add_gradient(x, g);
  return g;
}

bool StaticSolver::admissible(const Eigen::VectorXd& x) const {
  if (!body_.admissible(x)) return false;
  for (const Potential* p : potentials_)
    if (!p->admissible(x)) return false;
  return true;
}

void StaticSolver::ensure_system() {
  std::vector<int> free_index(static_cast<size_t>(3 * body_.vertex_count()), 0);
  for (const auto& [dof, value] : prescribed_) free_index[static_cast<size_t>(dof)] = -1;
  int next = 0;
  for (int& f : free_index)
    if (f == 0) f = next++;
  if (system_ && free_index == system_free_index_) return;
  system_ = std::make_unique<SparseSystem>(body_.tets(), body_.vertex_count(), free_index);
  system_free_index_ = std::move(free_index);
}

NewtonReport StaticSolver::solve(Eigen::VectorXd& x, const NewtonOptions& options) {
  const auto start = Clock::now();
  if (x.size() != 3 * body_.vertex_count())
    throw Error(fmt::format("initial positions have {} entries, expected {}", x.size(), 3 * body_.vertex_count()));
  if (!admissible(x)) throw Error("the initial state is inadmissible (an inverted element or a penetrating contact)");
  ensure_system();
  const auto& free_index = system_->free_index();
  const Eigen::Index n_free = system_->free_count();

  // Below this the residual is round-off: forces of a strain of 1e-13 on the whole body.
  const Eigen::VectorXd& rest = body_.rest_positions();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index v = 0; v < body_.vertex_count(); ++v) {
    lo = lo.cwiseMin(rest.segment<3>(3 * v));
    hi = hi.cwiseMax(rest.segment<3>(3 * v));
  }
  const double length = (hi - lo).norm();
  const double round_off = 1e-13 * body_.material().mu * length * length;

  NewtonReport report;
  Eigen::VectorXd delta_d = Eigen::VectorXd::Zero(x.size());
  for (int iteration = 0;; ++iteration) {
    if (options.check_cancelled) options.check_cancelled();
    NewtonIteration it;
    Eigen::VectorXd g_body = Eigen::VectorXd::Zero(x.size());
    body_.add_gradient(x, g_body);
    Eigen::VectorXd g_potentials = Eigen::VectorXd::Zero(x.size());
    for (const Potential* p : potentials_) p->add_gradient(x, g_potentials);
    const Eigen::VectorXd g = g_body + g_potentials - f_ext_;
    Eigen::VectorXd g_free(n_free);
    double reaction_sq = 0, remaining = 0;
    for (Eigen::Index d = 0; d < x.size(); ++d) {
      if (free_index[static_cast<size_t>(d)] >= 0) {
        g_free(free_index[static_cast<size_t>(d)]) = g(d);
        delta_d(d) = 0;
      } else {
        reaction_sq += g(d) * g(d);
        delta_d(d) = prescribed_.at(d) - x(d);
        remaining = std::max(remaining, std::abs(delta_d(d)));
      }
    }
    it.residual = g_free.norm();
    it.force_scale = std::max({f_ext_.norm(), std::sqrt(reaction_sq), g_potentials.norm()});
    it.energy = energy(x);
    report.residual = it.residual;
    report.force_scale = it.force_scale;
    if (remaining > 0 && remaining <= 1e-14 * length) {  // a last sliver left by a shortened step
      for (const auto& [dof, value] : prescribed_) x(dof) = value;
      continue;
    }
    const bool at_targets = remaining == 0;
    if (at_targets && (it.residual <= options.relative_tolerance * it.force_scale || it.residual <= round_off)) {
      report.iterations.push_back(it);
      report.seconds = seconds_since(start);
      return report;
    }
    if (iteration >= options.max_iterations) {
      report.iterations.push_back(it);
      throw Error(fmt::format(
          "Newton did not converge in {} iterations (relative residual {:.3e} > tolerance {:.1e}{}); relative "
          "residual history: {}",
          options.max_iterations, it.force_scale > 0 ? it.residual / it.force_scale : it.residual,
          options.relative_tolerance, at_targets ? "" : fmt::format(", prescribed values still {:.3g} m away", remaining),
          report.history()));
    }

    // The exact Hessian first: near a stable equilibrium it is positive definite and Newton
    // converges quadratically. Where it is not (the Cholesky factorisation says so), the element
    // tangents are projected to positive semi-definite, which always gives a descent direction.
    // While the last factorisation still preconditions the new matrix well, conjugate gradients
    // solve it (a descent direction too, started from zero) and nothing is factorised.
    Eigen::VectorXd step_free;
    for (bool project : {false, true}) {
      auto ta = Clock::now();
      system_->begin(at_targets ? nullptr : &delta_d);
      for (Eigen::Index t = 0; t < body_.tet_count(); ++t) system_->add_tet(t, body_.element_hessian(x, t, project));
      for (const Potential* p : potentials_) p->add_hessian(x, *system_);
      it.assembly_seconds += seconds_since(ta);
      const Eigen::VectorXd rhs = -(g_free + system_->coupling());
      if (!project && options.krylov_iterations > 0) {
        auto ts = Clock::now();
        const bool solved = linear_solver_.preconditioned_cg(system_->matrix(), rhs, forcing_term(report, it, options),
                                                             options.krylov_iterations, step_free, it.cg_iterations);
        it.solve_seconds += seconds_since(ts);
        if (solved) break;
      }
      auto tf = Clock::now();
      const bool factored = project ? (linear_solver_.factorize(system_->matrix()), true)
                                    : linear_solver_.try_factorize(system_->matrix());
      it.factor_seconds += seconds_since(tf);
      if (!factored) continue;
      it.factorised = true;
      auto ts = Clock::now();
      step_free = linear_solver_.solve(rhs);
      it.solve_seconds += seconds_since(ts);
      it.projected = project;
      break;
    }
    if (!step_free.allFinite()) throw Error("the Newton step is not finite (singular system)");

    auto t3 = Clock::now();
    Eigen::VectorXd step = delta_d;
    for (Eigen::Index d = 0; d < x.size(); ++d)
      if (free_index[static_cast<size_t>(d)] >= 0) step(d) = step_free(free_index[static_cast<size_t>(d)]);
    const double slope = g.dot(step);
    double alpha = 1;
    bool accepted = false;
    Eigen::VectorXd trial;
    for (int halving = 0; halving <= options.max_halvings; ++halving, alpha *= 0.5) {
      trial = x + alpha * step;
      if (!admissible(trial)) continue;
      const double e = energy(trial);
      if (!std::isfinite(e)) continue;
      // While the boundary still moves the energy may rise; only admissibility counts then.
      if (!at_targets || e <= it.energy + options.armijo * alpha * slope) {
        accepted = true;
        break;
      }
      // Near the solution energy differences drown in round-off; a smaller gradient is progress.
      if (std::abs(e - it.energy) <= 1e-12 * std::abs(it.energy) + round_off * length) {
        Eigen::VectorXd g_trial = gradient(trial);
        double trial_sq = 0;
        for (Eigen::Index d = 0; d < x.size(); ++d)
          if (free_index[static_cast<size_t>(d)] >= 0) trial_sq += g_trial(d) * g_trial(d);
        if (std::sqrt(trial_sq) < it.residual) {
          accepted = true;
          break;
        }
      }
    }
    it.line_search_seconds = seconds_since(t3);
    if (!accepted) {
      report.iterations.push_back(it);
      throw Error(fmt::format(
          "the line search found no admissible decrease after {} halvings (an element would invert or contact "
          "would penetrate); relative residual history: {}",
          options.max_halvings, report.history()));
    }
    it.step = alpha;
    x = trial;
    if (alpha == 1)  // land exactly on the prescribed values
      for (const auto& [dof, value] : prescribed_) x(dof) = value;
    report.iterations.push_back(it);
  }
}

}  // namespace pipeline::fem
