#include "contact_simulation.h"

#include "contact_points.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

namespace pipeline::fem {

RigidPose interpolate(const RigidPose& a, const RigidPose& b, double s) {
  RigidPose p;
  const Eigen::Quaterniond qa(a.rotation), qb(b.rotation);
  p.rotation = qa.slerp(s, qb).toRotationMatrix();
  p.translation = (1 - s) * a.translation + s * b.translation;
  return p;
}

ContactSimulation::ContactSimulation(const TetMesh& mesh, StaticSolver& solver,
                                     std::vector<const LevelSet*> obstacles, std::vector<RigidPose> poses,
                                     const ContactOptions& options, const std::vector<const Potential*>& supports)
    : solver_(solver), level_sets_(std::move(obstacles)), poses_(std::move(poses)), options_(options) {
  if (level_sets_.size() != poses_.size())
    throw Error(fmt::format("{} obstacles but {} poses", level_sets_.size(), poses_.size()));
  if (options.friction < 0) throw Error(fmt::format("friction coefficient must be >= 0, got {}", options.friction));
  if (!(options.slip_threshold > 0)) throw Error("the friction slip threshold must be positive");
  for (const LevelSet* l : level_sets_)
    if (l->half_band() <= options.dhat)
      throw Error(fmt::format("the level set's half band ({} m) must exceed the contact distance dhat ({} m)",
                              l->half_band(), options.dhat));
  // kappa_q = E A_q / dhat (see contact.h), E from the Lame parameters.
  const NeoHookean& m = solver.body().material();
  const double young = m.mu * (3 * m.lambda + 2 * m.mu) / (m.lambda + m.mu);
  std::vector<ContactPoint> points = surface_contact_points(mesh, young, options.dhat, options.contact_spacing);
  barrier_ = std::make_unique<BarrierContact>(std::move(points), options.dhat);
  friction_ = std::make_unique<LaggedFriction>(options.friction, options.slip_threshold);
  barrier_->set_obstacles(obstacles_at(poses_));
  std::vector<const Potential*> potentials = {barrier_.get(), friction_.get()};
  potentials.insert(potentials.end(), supports.begin(), supports.end());
  solver_.set_potentials(std::move(potentials));
}

std::vector<Obstacle> ContactSimulation::obstacles_at(const std::vector<RigidPose>& poses) const {
  std::vector<Obstacle> out;
  for (size_t i = 0; i < level_sets_.size(); ++i) out.push_back({level_sets_[i], poses[i]});
  return out;
}

void ContactSimulation::lag_friction(const Eigen::VectorXd& x, const std::vector<RigidPose>& from,
                                     const std::vector<RigidPose>& to) {
  std::vector<LaggedFriction::Contact> contacts;
  if (options_.friction > 0) {
    const auto& points = barrier_->points();
    const double dhat = options_.dhat;
    for (size_t o = 0; o < level_sets_.size(); ++o) {
      const Obstacle at{level_sets_[o], from[o]};
      for (size_t i = 0; i < points.size(); ++i) {
        Eigen::Vector3d n;
        const Eigen::Vector3d p = points[i].position(x);
        const double d = obstacle_distance(at, p, &n);
        if (!(d > 0 && d < dhat)) continue;
        const double lambda =
            -points[i].kappa * (-2 * (d - dhat) * std::log(d / dhat) - (d - dhat) * (d - dhat) / d) * n.norm();
        if (!(lambda > 0)) continue;
        // The obstacle point touching the contact point now, carried to the obstacle's next pose.
        contacts.push_back({i, o, points[i], lambda, tangent_basis(n.normalized()), to[o].apply(from[o].inverse_apply(p))});
      }
    }
  }
  friction_->set_contacts(std::move(contacts));
}

void ContactSimulation::solve_lagged(Eigen::VectorXd& x, const std::vector<RigidPose>& from, StepStats& stats) {
  const Eigen::VectorXd start = x;
  const int cap = std::max(1, options_.max_lagged_updates);
  double excess = 0;
  int pass = 0;
  for (; pass < cap; ++pass) {
    // Pass 0 lags the normal forces of the state before the move; later passes those just found,
    // always measuring slip from the start of the step.
    if (pass == 0) {
      lag_friction(start, from, poses_);
    } else {
      // Normal forces and normals at the new solution; anchors stay where the start state's
      // contact points went with the obstacles.
      std::map<std::pair<size_t, size_t>, Eigen::Vector3d> anchors;
      for (const auto& c : friction_->contacts()) anchors[{c.obstacle, c.index}] = c.anchor;
      lag_friction(x, poses_, poses_);
      std::vector<LaggedFriction::Contact> updated = friction_->contacts();
      for (auto& c : updated) {
        const auto previous = anchors.find({c.obstacle, c.index});
        // A point new to contact has not slipped yet.
        c.anchor = previous != anchors.end() ? previous->second : c.point.position(x);
      }
      friction_->set_contacts(std::move(updated));
    }
    x = start;
    NewtonReport r = solver_.solve(x, options_.newton);
    stats.newton_iterations += r.newton_steps();
    stats.residual = r.residual;
    stats.force_scale = r.force_scale;
    ++stats.lagged_solves;
    if (options_.friction == 0) break;
    excess = coulomb_excess_at(x);
    if (excess <= options_.coulomb_tolerance) break;
  }
  if (pass == cap) ++stats.unconverged_friction;
  stats.coulomb_excess = std::max(stats.coulomb_excess, excess);
}

double ContactSimulation::coulomb_excess_at(const Eigen::VectorXd& x) const {
  const auto& points = barrier_->points();
  std::vector<double> magnitude;
  std::vector<Eigen::Vector3d> normal;
  barrier_->normal_forces(x, magnitude, normal);
  Eigen::VectorXd lambda(static_cast<Eigen::Index>(points.size())), normals(3 * lambda.size());
  for (size_t i = 0; i < points.size(); ++i) {
    lambda(static_cast<Eigen::Index>(i)) = magnitude[i];
    normals.segment<3>(3 * static_cast<Eigen::Index>(i)) = normal[i];
  }
  return coulomb_excess(friction_->point_forces(x, points.size()), lambda, normals, options_.friction);
}

double coulomb_excess(const Eigen::VectorXd& friction_force, const Eigen::VectorXd& normal_force,
                      const Eigen::VectorXd& normals, double mu) {
  double excess = 0, capacity = 0;
  for (Eigen::Index v = 0; v < normal_force.size(); ++v) {
    const Eigen::Vector3d f = friction_force.segment<3>(3 * v), n = normals.segment<3>(3 * v);
    const double tangential = (f - f.dot(n) * n).norm();
    excess += std::max(0.0, tangential - mu * normal_force(v));
    capacity += mu * normal_force(v);
  }
  if (capacity > 0) return excess / capacity;
  return excess > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

void StepStats::add(const StepStats& o) {
  substeps += o.substeps;
  newton_iterations += o.newton_iterations;
  residual = o.residual;
  force_scale = o.force_scale;
  lagged_solves += o.lagged_solves;
  unconverged_friction += o.unconverged_friction;
  coulomb_excess = std::max(coulomb_excess, o.coulomb_excess);
}

StepStats ContactSimulation::settle(Eigen::VectorXd& x) {
  StepStats stats;
  barrier_->set_obstacles(obstacles_at(poses_));
  solve_lagged(x, poses_, stats);
  stats.substeps = 1;
  return stats;
}

StepStats ContactSimulation::step(Eigen::VectorXd& x, const std::vector<RigidPose>& target) {
  if (target.size() != poses_.size()) throw Error("step: one target pose per obstacle is needed");
  StepStats stats;
  const std::vector<RigidPose> begin = poses_;
  double s = 0;
  while (s < 1) {
    if (stats.substeps >= options_.max_substeps)
      throw Error(fmt::format("the obstacles advanced only {:.0f}% of the step in {} substeps (a contact point blocks them)",
                              100 * s, options_.max_substeps));
    // The furthest advance that keeps every contact point outside the obstacles, by bisection.
    double next = 1;
    std::vector<RigidPose> trial;
    for (int halving = 0;; ++halving) {
      trial.clear();
      for (size_t o = 0; o < begin.size(); ++o) trial.push_back(interpolate(begin[o], target[o], next));
      barrier_->set_obstacles(obstacles_at(trial));
      if (barrier_->admissible(x)) break;
      if (halving == 30) throw Error("no admissible obstacle advance: a contact point is inside an obstacle already");
      next = s + (next - s) / 2;
    }
    const std::vector<RigidPose> from = poses_;
    poses_ = trial;
    solve_lagged(x, from, stats);
    ++stats.substeps;
    s = next;
  }
  return stats;
}

Eigen::VectorXd ContactSimulation::contact_forces(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
  barrier_->add_gradient(x, g);
  friction_->add_gradient(x, g);
  return -g;
}

}  // namespace pipeline::fem
