#include "mirror_planner.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

namespace pipeline::baxter {

Eigen::VectorXd force_distribution(const Eigen::VectorXd& f, double epsilon, const std::string& what) {
  if (f.size() == 0) throw Error(fmt::format("{}: the force distribution has no vertices", what));
  if (!f.allFinite()) throw Error(fmt::format("{}: the force magnitudes are not all finite", what));
  if ((f.array() < 0).any()) throw Error(fmt::format("{}: force magnitudes must not be negative", what));
  const double z = f.sum();
  const double v = static_cast<double>(f.size());
  Eigen::VectorXd p = z > 0 ? Eigen::VectorXd(f / z) : Eigen::VectorXd::Constant(f.size(), 1.0 / v);
  return (p.array() + epsilon) / (1 + v * epsilon);
}

double kl_divergence(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  double d = 0;
  for (Eigen::Index v = 0; v < p.size(); ++v)
    if (p[v] > 0) d += p[v] * std::log(p[v] / q[v]);
  return d;
}

Eigen::VectorXd primitive_magnitudes(const PrimitiveForce& p, Eigen::Index vertices, const std::string& what) {
  Eigen::VectorXd m = p.magnitude;
  if (m.size() == 0 && p.force.rows() > 0) m = p.force.rowwise().norm();
  if (m.size() != vertices)
    throw Error(fmt::format("force distributions on different vertex sets: primitive '{}' of {} has {} magnitudes for {} "
                            "vertices",
                            p.primitive, what, m.size(), vertices));
  return m;
}

bool has_state_discontinuity(const std::vector<HoiUnit>& units) {
  for (size_t i = 0; i + 1 < units.size(); ++i)
    if (units[i].post_state != units[i + 1].pre_state) return true;
  return false;
}

std::vector<RepairedUnit> repair_state_discontinuities(const std::vector<HoiUnit>& units,
                                                       const std::vector<std::vector<HoiUnit>>& corpus,
                                                       const Eigen::MatrixX2d& states, const std::string& what) {
  auto state = [&](int s) -> Eigen::Vector2d {
    if (s < 0 || s >= states.rows())
      throw Error(fmt::format("{}: state index {} outside the {} state values", what, s, states.rows()));
    return states.row(s).transpose();
  };
  // Mean state change of each force type over the corpus: Delta s = <d_j - d_i, theta_j - theta_i>.
  std::map<int, std::pair<Eigen::Vector2d, int>> change;
  for (const auto& seq : corpus)
    for (const auto& u : seq) {
      auto& [sum, n] = change.try_emplace(u.force_type, Eigen::Vector2d::Zero(), 0).first->second;
      sum += state(u.post_state) - state(u.pre_state);
      ++n;
    }
  std::vector<RepairedUnit> out;
  for (size_t i = 0; i < units.size(); ++i) {
    out.push_back({units[i], false});
    if (i + 1 == units.size() || units[i].post_state == units[i + 1].pre_state) continue;
    const Eigen::Vector2d gap = state(units[i + 1].pre_state) - state(units[i].post_state);
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const auto& [type, sum_n] : change) {
      const double d = (gap - sum_n.first / sum_n.second).norm();
      if (d < best_distance) best_distance = d, best = type;
    }
    if (best < 0) throw Error(fmt::format("{}: no force type with a state change to repair a discontinuity", what));
    HoiUnit bridge;
    bridge.pre_state = units[i].post_state;
    bridge.force_type = best;
    bridge.post_state = units[i + 1].pre_state;
    out.push_back({bridge, true});
  }
  return out;
}

PrimitiveEffect primitive_effect(const Primitive& primitive) {
  PrimitiveEffect e;
  for (const MotionStep& s : primitive.steps) {
    if (s.kind == MotionStep::Kind::Translate) e.rise += s.translation.z(), e.shift += s.translation.head<2>();
    if (s.kind == MotionStep::Kind::Rotate) e.turn += s.angle;
    if (s.kind == MotionStep::Kind::Gripper) e.gripper = s.close ? 1 : -1;
  }
  return e;
}

bool agrees_with_state_change(const PrimitiveEffect& e, double delta_distance, double delta_angle, bool seated) {
  if (delta_distance == 0 && delta_angle == 0) return e.turn == 0 && (e.rise == 0 || (e.rise < 0 && seated));
  return e.turn * delta_angle > 0 || e.rise * delta_distance > 0;
}

int steps_for_change(const PrimitiveEffect& e, double delta_distance, double delta_angle) {
  double steps = 0;
  if (e.rise * delta_distance > 0) steps = std::max(steps, std::abs(delta_distance / e.rise));
  if (e.turn * delta_angle > 0) steps = std::max(steps, std::abs(delta_angle / e.turn));
  return std::max(1, static_cast<int>(std::lround(steps)));
}

namespace {

// Whether two primitives are one pure motion mirrored by a vertical plane through the lid's axis:
// opposite turns, or opposite sideways moves.
bool mirrored(const PrimitiveEffect& a, const PrimitiveEffect& b) {
  auto pure = [](const PrimitiveEffect& e) { return e.rise == 0 && e.gripper == 0 && (e.turn == 0) != e.shift.isZero(); };
  if (!pure(a) || !pure(b)) return false;
  if (a.turn != 0) return b.turn == -a.turn;
  return b.turn == 0 && (a.shift + b.shift).norm() <= 1e-9 * a.shift.norm();
}

}  // namespace

double kl_tie_tolerance(const Eigen::VectorXd& kl_row, const std::vector<PrimitiveEffect>& effects, double floor) {
  double gap = floor;
  for (size_t m = 0; m < effects.size(); ++m)
    for (size_t n = m + 1; n < effects.size(); ++n)
      if (mirrored(effects[m], effects[n]))
        gap = std::max(gap, std::abs(kl_row[static_cast<Eigen::Index>(m)] - kl_row[static_cast<Eigen::Index>(n)]));
  return gap;
}

MirrorResult plan_mirroring(const HoiSequences& parse, const PrimitiveForces& sim, const HoiSequences* corpus,
                            const RobotPrimitives* robot, const MirrorOptions& o) {
  if (parse.sequences.empty() || o.sequence >= parse.sequences.size() || parse.sequences[o.sequence].empty())
    throw Error("input 'parse': the parse tree has no hoi units");
  if (sim.primitives.empty()) throw Error("input 'primitive_forces': no simulated primitives");
  if (!robot && (o.break_ties_by_state_change || o.match_state_change || o.grasp_before_contact))
    throw Error("the mirroring planner needs the robot's primitives to weigh state changes or insert grasps");
  if (!(o.tie_tolerance >= 0)) throw Error(fmt::format("tie_tolerance must be >= 0 nats, got {}", o.tie_tolerance));
  const Eigen::Index vertices = parse.force_means.cols();
  if (sim.vertices.rows() != vertices)
    throw Error(fmt::format(
        "force distributions on different vertex sets: input 'parse' has F_k over {} vertices, input "
        "'primitive_forces' (mesh '{}') over {}",
        vertices, sim.mesh_name, sim.vertices.rows()));
  MirrorResult r;
  const auto& corpus_sequences = corpus ? corpus->sequences : parse.sequences;
  r.units = repair_state_discontinuities(parse.sequences[o.sequence], corpus_sequences, parse.state_values,
                                         "input 'parse'");
  std::vector<Eigen::VectorXd> q;
  std::vector<PrimitiveEffect> effects;
  std::string close_name;
  for (const auto& p : sim.primitives) {
    const Eigen::VectorXd m = primitive_magnitudes(p, vertices, "input 'primitive_forces'");
    q.push_back(force_distribution(m, o.epsilon, fmt::format("input 'primitive_forces', primitive '{}'", p.primitive)));
    r.primitive_names.push_back(p.primitive);
    if (robot) {
      const Primitive* motion = robot->find(p.primitive);
      if (!motion)
        throw Error(fmt::format("input 'primitive_forces': primitive '{}' is not in the robot's dictionary (input 'robot')",
                                p.primitive));
      effects.push_back(primitive_effect(*motion));
    }
  }
  if (o.grasp_before_contact) {
    for (const Primitive& p : robot->primitives)
      if (close_name.empty() && primitive_effect(p).gripper > 0) close_name = p.name;
    if (close_name.empty())
      throw Error("input 'robot': no primitive of the dictionary closes the gripper, so none can grasp before the others");
  }
  r.kl.resize(static_cast<Eigen::Index>(r.units.size()), static_cast<Eigen::Index>(q.size()));
  bool holding = false;
  for (size_t i = 0; i < r.units.size(); ++i) {
    const HoiUnit& unit = r.units[i].unit;
    const int k = unit.force_type;
    if (k < 0 || k >= parse.force_means.rows())
      throw Error(fmt::format("input 'parse': hoi unit {} has force type {}, but there are {} force means", i, k,
                              parse.force_means.rows()));
    const Eigen::VectorXd p =
        force_distribution(parse.force_means.row(k).transpose(), o.epsilon, fmt::format("input 'parse', F_{}", k));
    double delta_distance = 0, delta_angle = 0;
    bool seated = false;
    const bool weigh_state = o.match_state_change || o.break_ties_by_state_change;
    if (weigh_state) {
      const auto& s = parse.state_values;
      if (unit.pre_state < 0 || unit.post_state < 0 || unit.pre_state >= s.rows() || unit.post_state >= s.rows())
        throw Error(fmt::format("input 'parse': hoi unit {} names a state outside the {} state values", i, s.rows()));
      delta_distance = s(unit.post_state, 0) - s(unit.pre_state, 0);
      delta_angle = s(unit.post_state, 1) - s(unit.pre_state, 1);
      seated = s(unit.pre_state, 0) <= s.col(0).minCoeff();
    }
    const auto row = static_cast<Eigen::Index>(i);
    for (size_t m = 0; m < q.size(); ++m) r.kl(row, static_cast<Eigen::Index>(m)) = kl_divergence(p, q[m]);
    Eigen::Index least = 0;
    const double least_kl = r.kl.row(row).minCoeff(&least);
    const double tolerance =
        o.break_ties_by_state_change ? kl_tie_tolerance(r.kl.row(row).transpose(), effects, o.tie_tolerance) : 0.0;
    // The candidates: every primitive within the tolerance of the least (the paper's rule), or
    // every primitive (our filter); of these the least divergent that agrees with the change.
    std::optional<size_t> best_admissible;
    for (size_t m = 0; m < q.size(); ++m) {
      const double d = r.kl(row, static_cast<Eigen::Index>(m));
      const bool candidate = o.match_state_change || d <= least_kl + tolerance;
      const bool admissible = weigh_state && agrees_with_state_change(effects[m], delta_distance, delta_angle, seated);
      if (candidate && admissible && (!best_admissible || d < r.kl(row, static_cast<Eigen::Index>(*best_admissible))))
        best_admissible = m;
    }
    // A unit with which no candidate agrees keeps the plain argmin of eq. 8.
    const size_t chosen = best_admissible.value_or(static_cast<size_t>(least));
    r.least.push_back(static_cast<size_t>(least));
    r.tie_tolerance.push_back(tolerance);
    r.chosen.push_back(chosen);
    r.admissible_found.push_back(!o.match_state_change || best_admissible.has_value());
    const int gripper = effects.empty() ? 0 : effects[chosen].gripper;
    if (o.grasp_before_contact && gripper == 0 && !holding) {
      PlanStep grasp;
      grasp.action = close_name;
      grasp.origin = "repair:grasp";
      grasp.hoi = static_cast<int>(i);
      grasp.force_type = k;
      r.plan.steps.push_back(grasp);
      holding = true;
    }
    if (gripper != 0) holding = gripper > 0;
    PlanStep step;
    step.action = r.primitive_names[chosen];
    step.origin = r.units[i].origin();
    step.hoi = static_cast<int>(i);
    step.force_type = k;
    step.kl = r.kl(row, static_cast<Eigen::Index>(chosen));
    const bool causes = weigh_state && (delta_distance != 0 || delta_angle != 0) &&
                        agrees_with_state_change(effects[chosen], delta_distance, delta_angle, seated);
    const int repeats = causes ? steps_for_change(effects[chosen], delta_distance, delta_angle) : 1;
    for (int n = 0; n < repeats; ++n) r.plan.steps.push_back(step);
  }
  return r;
}

}  // namespace pipeline::baxter
