#include "problem_builder.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace pipeline::qlearn {
namespace {

const ObjectStateSeries& series_of(const ObjectStates& states, const std::string& demo_id) {
  for (const ObjectStateSeries& s : states.demos)
    if (s.demo_id == demo_id) return s;
  throw Error(fmt::format("object states: no series for demonstration '{}'", demo_id));
}

void check_series(const ObjectStateSeries& s) {
  if (s.distance.size() != s.time.size() || s.angle.size() != s.time.size())
    throw Error(fmt::format("object states of '{}': {} times, {} distances, {} angles", s.demo_id, s.time.size(),
                            s.distance.size(), s.angle.size()));
  if (s.time.size() == 0) throw Error(fmt::format("object states of '{}': no samples", s.demo_id));
  for (Eigen::Index i = 0; i < s.time.size(); ++i) {
    if (!std::isfinite(s.time[i]) || !std::isfinite(s.distance[i]) || !std::isfinite(s.angle[i]))
      throw Error(fmt::format("object states of '{}': sample {} is not finite (t {}, d {}, theta {})", s.demo_id, i,
                              s.time[i], s.distance[i], s.angle[i]));
    if (i > 0 && s.time[i] < s.time[i - 1])
      throw Error(fmt::format("object states of '{}': time goes backwards at sample {}", s.demo_id, i));
  }
}

// Linear interpolation of v at time t, clamped at the ends.
double interpolate(const Eigen::VectorXd& time, const Eigen::VectorXd& v, double t) {
  const double* begin = time.data();
  const double* end = begin + time.size();
  const double* it = std::lower_bound(begin, end, t);
  if (it == begin) return v[0];
  if (it == end) return v[time.size() - 1];
  const Eigen::Index i = it - begin;
  const double span = time[i] - time[i - 1];
  const double w = span > 0 ? (t - time[i - 1]) / span : 1.0;
  return (1 - w) * v[i - 1] + w * v[i];
}

int bin_of(double normalised, int bins) {
  return std::clamp(static_cast<int>(std::floor(normalised * bins)), 0, bins - 1);
}

}  // namespace

Eigen::MatrixX2d segment_states(const ForceTypes& forces, const ObjectStates& states) {
  Eigen::MatrixX2d out(static_cast<Eigen::Index>(forces.segments.size()), 2);
  std::map<int, int> segments_seen;
  for (size_t i = 0; i < forces.segments.size(); ++i) {
    const ForceSegment& seg = forces.segments[i];
    const ObjectStateSeries& s = series_of(states, forces.demo_ids.at(static_cast<size_t>(seg.demo)));
    check_series(s);
    const int index_in_demo = segments_seen[seg.demo]++;
    if (states.per_segment) {
      if (index_in_demo >= s.time.size())
        throw Error(fmt::format("object states of '{}' are per segment but have {} entries, fewer than its segments",
                                s.demo_id, s.time.size()));
      out.row(static_cast<Eigen::Index>(i)) << s.distance[index_in_demo], s.angle[index_in_demo];
      continue;
    }
    // The mean over the segment's samples (eq. 4); a segment between two samples takes the
    // interpolated state at its middle.
    double d = 0, theta = 0;
    int count = 0;
    for (Eigen::Index k = 0; k < s.time.size(); ++k)
      if (s.time[k] >= seg.t_begin && s.time[k] <= seg.t_end) d += s.distance[k], theta += s.angle[k], ++count;
    if (count > 0) {
      out.row(static_cast<Eigen::Index>(i)) << d / count, theta / count;
    } else {
      const double mid = 0.5 * (seg.t_begin + seg.t_end);
      out.row(static_cast<Eigen::Index>(i)) << interpolate(s.time, s.distance, mid), interpolate(s.time, s.angle, mid);
    }
  }
  return out;
}

BuiltProblem build_problem(const ForceTypes& forces, const ObjectStates& states, const ProblemOptions& options) {
  if (options.distance_bins < 1 || options.angle_bins < 1)
    throw Error(fmt::format("distance_bins and angle_bins must be at least 1, got {} and {}", options.distance_bins,
                            options.angle_bins));
  if (options.max_steps < 1) throw Error(fmt::format("max_steps must be at least 1, got {}", options.max_steps));
  if (forces.segments.empty()) throw Error("force types: no segments");
  const int actions = static_cast<int>(forces.centroids.rows());
  BuiltProblem built;
  DecisionProblem& p = built.problem;
  p.distance_bins = options.distance_bins;
  p.angle_bins = options.angle_bins;
  p.goal_reward = options.goal_reward;
  p.failure_reward = options.failure_reward;
  p.step_reward = options.step_reward;
  p.max_steps = options.max_steps;
  p.force_means = forces.centroids;
  const int state_count = p.distance_bins * p.angle_bins;

  // Normalise to unit size (eq. 4) over all segments of all demonstrations.
  Eigen::MatrixX2d values = segment_states(forces, states);
  if (!states.normalised) {
    for (int c = 0; c < 2; ++c) {
      const double low = values.col(c).minCoeff(), high = values.col(c).maxCoeff();
      if (high > low) {
        values.col(c) = (values.col(c).array() - low) / (high - low);
      } else {
        values.col(c).setZero();
        built.warnings.push_back(fmt::format("the segments' {} never changes; every state has the same {} bin",
                                             c == 0 ? "distance" : "angle", c == 0 ? "distance" : "angle"));
      }
    }
  } else if ((values.array() < -1e-9).any() || (values.array() > 1 + 1e-9).any()) {
    throw Error("object states are marked normalised but have values outside [0, 1]");
  }

  p.state_values.resize(state_count, 2);
  for (int db = 0; db < p.distance_bins; ++db)
    for (int ab = 0; ab < p.angle_bins; ++ab)
      p.state_values.row(db * p.angle_bins + ab) << (db + 0.5) / p.distance_bins, (ab + 0.5) / p.angle_bins;
  const int goal_bin = bin_of(options.goal_distance, p.distance_bins);
  for (int s = 0; s < state_count; ++s)
    if (s / p.angle_bins >= goal_bin) p.goal_states.push_back(s);

  // Walks, cut after the first goal state.
  std::map<std::pair<int, int>, std::map<int, int>> observed;  // (state, action) -> next -> count
  std::set<int> starts;
  size_t segment = 0;
  for (size_t d = 0; d < forces.demo_ids.size(); ++d) {
    DemoWalk walk;
    walk.demo_id = forces.demo_ids[d];
    for (; segment < forces.segments.size() && forces.segments[segment].demo == static_cast<int>(d); ++segment) {
      if (walk.reaches_goal) continue;
      const int s = bin_of(values(static_cast<Eigen::Index>(segment), 0), p.distance_bins) * p.angle_bins +
                    bin_of(values(static_cast<Eigen::Index>(segment), 1), p.angle_bins);
      walk.states.push_back(s);
      walk.force_types.push_back(forces.segments[segment].type);
      walk.reaches_goal = p.is_goal(s);
    }
    for (size_t i = 0; i + 1 < walk.states.size(); ++i)
      ++observed[{walk.states[i], walk.force_types[i]}][walk.states[i + 1]];
    if (walk.states.empty()) {
      built.warnings.push_back(fmt::format("demonstration '{}' has no segments", walk.demo_id));
    } else if (!walk.reaches_goal) {
      built.warnings.push_back(fmt::format(
          "demonstration '{}' never reaches the goal (normalised distance >= {}); its transitions are kept but it "
          "yields no hoi sequence",
          walk.demo_id, options.goal_distance));
    } else if (p.is_goal(walk.states.front())) {
      built.warnings.push_back(fmt::format("demonstration '{}' starts at the goal", walk.demo_id));
    } else {
      starts.insert(walk.states.front());
    }
    p.demos.push_back(std::move(walk));
  }
  if (starts.empty())
    throw Error(fmt::format("no demonstration reaches the goal (normalised distance >= {}) from a non-goal state: "
                            "there is nothing to learn; check the object states or lower goal_distance",
                            options.goal_distance));
  p.start_states.assign(starts.begin(), starts.end());

  // Deterministic dynamics, as the paper assumes: where demonstrations disagree, the most
  // frequent successor (the smaller state on a tie) is kept.
  p.next_state = Eigen::MatrixXi::Constant(state_count, actions, -1);
  int ambiguous = 0;
  for (const auto& [pair, successors] : observed) {
    auto best = std::max_element(successors.begin(), successors.end(),
                                 [](const auto& a, const auto& b) { return a.second < b.second; });
    p.next_state(pair.first, pair.second) = best->first;
    if (successors.size() > 1) ++ambiguous;
  }
  if (ambiguous > 0)
    built.warnings.push_back(fmt::format("{} (state, force type) pairs lead to different states in different "
                                         "demonstrations; the most frequent successor is kept",
                                         ambiguous));
  return built;
}

}  // namespace pipeline::qlearn
