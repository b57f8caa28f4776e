#include "clock_sync.h"

#include "align.h"
#include "tracks.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::mocap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Angular speed (rad/s) of a track at the grid times n * step, n = first, first + 1, ...: the angle
// of the rotation from t - w/2 to t + w/2, over w. NaN where either end is not valid.
struct Speed {
  long first = 0;
  Eigen::VectorXd value;
};

Speed angular_speed(const RigidBodyTrack& track, const Eigen::VectorXd& time, double window, double step) {
  Speed s;
  const double half = window / 2;
  s.first = static_cast<long>(std::ceil((time(0) + half) / step));
  const long last = static_cast<long>(std::floor((time(time.size() - 1) - half) / step));
  const long n = std::max(0L, last - s.first + 1);
  Eigen::VectorXd before(n), after(n);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(s.first + k) * step;
    before(k) = t - half;
    after(k) = t + half;
  }
  const RigidBodyTrack a = resample(track, time, before), b = resample(track, time, after);
  s.value.resize(n);
  for (long k = 0; k < n; ++k) {
    const auto i = static_cast<size_t>(k);
    if (!a.valid[i] || !b.valid[i]) {
      s.value(k) = kNaN;
      continue;
    }
    s.value(k) = orientation_at(a, k).angularDistance(orientation_at(b, k)) / window;
  }
  return s;
}

RigidBodyTrack palm_track(const GloveRecording& glove) {
  RigidBodyTrack palm;
  palm.name = GloveLayout::kLinks[0];
  palm.position = Eigen::MatrixX3d::Zero(glove.time.size(), 3);
  palm.orientation = glove.quaternions.leftCols<4>();
  palm.valid.assign(static_cast<size_t>(glove.time.size()), true);
  return palm;
}

size_t finite_count(const Eigen::VectorXd& v) {
  return static_cast<size_t>(v.unaryExpr([](double x) { return std::isfinite(x) ? 1.0 : 0.0; }).sum());
}

// Pearson correlation of g[n] and m[n - lag] over the pairs where both are defined.
struct Correlation {
  double r = kNaN;
  size_t pairs = 0;
};

Correlation correlate(const Speed& g, const Speed& m, long lag) {
  // g index i is grid n = g.first + i; its partner is m index n - lag - m.first.
  const long shift = g.first - lag - m.first;
  const long begin = std::max(0L, -shift), end = std::min<long>(g.value.size(), m.value.size() - shift);
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  size_t n = 0;
  for (long i = begin; i < end; ++i) {
    const double x = g.value(i), y = m.value(i + shift);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
    ++n;
  }
  Correlation c;
  c.pairs = n;
  if (n < 3) return c;
  const double dn = static_cast<double>(n);
  const double vx = sxx - sx * sx / dn, vy = syy - sy * sy / dn;
  c.r = vx > 0 && vy > 0 ? (sxy - sx * sy / dn) / std::sqrt(vx * vy) : 0.0;
  return c;
}

void check(const ClockSyncOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("clock sync: {} must be positive, is {}", name, v));
  };
  positive(o.max_lag, "max_lag");
  positive(o.window, "window");
  positive(o.step, "step");
  positive(o.separation, "separation");
  if (!(o.min_residual_ratio >= 1)) throw Error(fmt::format("clock sync: min_residual_ratio must be at least 1, is {}", o.min_residual_ratio));
  if (!(o.min_overlap > 0 && o.min_overlap <= 1)) throw Error(fmt::format("clock sync: min_overlap must be in (0, 1], is {}", o.min_overlap));
  if (o.max_lag / o.step > 1e6) throw Error(fmt::format("clock sync: max_lag / step = {} lags, at most 1e6", o.max_lag / o.step));
}

}  // namespace

ClockOffset estimate_clock_offset(const GloveRecording& glove, const MocapRecording& mocap, const ClockSyncOptions& o) {
  check(o);
  const std::string& id = glove.id;
  if (glove.time.size() < 2 || mocap.time.size() < 2)
    throw Error(fmt::format("recording '{}': clock sync needs at least two glove and two mocap frames", id));
  if (glove.quaternions.cols() < 4 || glove.quaternions.rows() != glove.time.size())
    throw Error(fmt::format("recording '{}': the glove recording has no palm IMU orientations", id));
  const Speed g = angular_speed(palm_track(glove), glove.time, o.window, o.step);
  const Speed m = angular_speed(mocap.body(o.body), mocap.time, o.window, o.step);
  const size_t needed = static_cast<size_t>(std::ceil(o.min_overlap * static_cast<double>(std::min(finite_count(g.value), finite_count(m.value)))));

  const long max_lag = static_cast<long>(std::floor(o.max_lag / o.step));
  const long lags = 2 * max_lag + 1;
  std::vector<double> r(static_cast<size_t>(lags), kNaN);
  std::vector<size_t> pairs(static_cast<size_t>(lags), 0);
  long best = -1;
  for (long k = 0; k < lags; ++k) {
    const Correlation c = correlate(g, m, k - max_lag);
    pairs[static_cast<size_t>(k)] = c.pairs;
    if (c.pairs < std::max<size_t>(needed, 3) || !std::isfinite(c.r)) continue;
    r[static_cast<size_t>(k)] = c.r;
    if (best < 0 || c.r > r[static_cast<size_t>(best)]) best = k;
  }
  if (best < 0)
    throw Error(fmt::format("recording '{}': the glove ({:.2f}..{:.2f} s) and mocap ({:.2f}..{:.2f} s) streams do not "
                            "overlap by {:.0f}% at any offset within +-{} s (clock sync, max_lag)",
                            id, glove.time(0), glove.time(glove.time.size() - 1), mocap.time(0),
                            mocap.time(mocap.time.size() - 1), 100 * o.min_overlap, o.max_lag));
  ClockOffset out;
  out.id = id;
  const auto at = [&](long k) { return k >= 0 && k < lags ? r[static_cast<size_t>(k)] : kNaN; };
  out.correlation = at(best);
  out.samples = pairs[static_cast<size_t>(best)];
  double refine = 0;
  if (std::isfinite(at(best - 1)) && std::isfinite(at(best + 1))) {
    const double curvature = at(best - 1) - 2 * at(best) + at(best + 1);
    if (curvature < 0) refine = std::clamp(0.5 * (at(best - 1) - at(best + 1)) / curvature, -0.5, 0.5);
  }
  out.offset = (static_cast<double>(best - max_lag) + refine) * o.step;
  const long apart = static_cast<long>(std::ceil(o.separation / o.step));
  for (long k = 0; k < lags; ++k) {
    if (std::abs(k - best) < apart || !std::isfinite(at(k))) continue;
    const bool local_max = !(at(k - 1) > at(k)) && !(at(k + 1) > at(k));
    if (local_max && at(k) > out.side_peak) {
      out.side_peak = at(k);
      out.side_offset = static_cast<double>(k - max_lag) * o.step;
    }
  }
  // A peak on the search's edge is a slope, not a maximum: the offset may lie beyond it.
  if (best == 0 || best == lags - 1)
    throw Error(fmt::format("recording '{}': the best clock offset, {:.3f} s (correlation {:.3f}), is at the edge of the "
                            "search (+-{} s): the offset may be larger, raise max_lag",
                            id, out.offset, out.correlation, o.max_lag));
  if (!(out.correlation >= o.min_correlation))
    throw Error(fmt::format("recording '{}': the palm IMU's and '{}''s angular speeds correlate at most {:.3f} (offset "
                            "{:.3f} s), below min_correlation {}: within +-{} s (max_lag) the streams do not show the "
                            "same hand's motion",
                            id, o.body, out.correlation, out.offset, o.min_correlation, o.max_lag));
  // A noiseless match leaves nothing unexplained: floored at rounding so that the ratio stays finite.
  const double peak_residual = std::max(1 - out.correlation * out.correlation, std::numeric_limits<double>::epsilon());
  out.residual_ratio = (1 - out.side_peak * out.side_peak) / peak_residual;
  if (out.residual_ratio < o.min_residual_ratio)
    throw Error(fmt::format("recording '{}': ambiguous clock offset: correlation {:.3f} at {:.3f} s and {:.3f} at {:.3f} "
                            "s, which leaves only {:.2f} times the unexplained variance (min_residual_ratio {})",
                            id, out.correlation, out.offset, out.side_peak, out.side_offset, out.residual_ratio,
                            o.min_residual_ratio));
  return out;
}

std::vector<ClockOffset> synchronise(const GloveStreams& glove, MocapRecordings& mocap, const ClockSyncOptions& o) {
  std::vector<ClockOffset> out;
  for (const GloveRecording& g : glove.recordings) {
    MocapRecording& m = mocap_partner(mocap, g.id);
    out.push_back(estimate_clock_offset(g, m, o));
    m.time.array() += out.back().offset;
  }
  return out;
}

Table offsets_table(const std::vector<ClockOffset>& offsets) {
  std::vector<std::string> ids;
  std::vector<double> offset, correlation, side, side_at, ratio, samples;
  for (const ClockOffset& c : offsets) {
    ids.push_back(c.id);
    offset.push_back(c.offset), correlation.push_back(c.correlation), side.push_back(c.side_peak);
    side_at.push_back(c.side_offset), ratio.push_back(c.residual_ratio), samples.push_back(static_cast<double>(c.samples));
  }
  Table table;
  table.add("id", ids).add("offset", offset).add("correlation", correlation).add("side_peak", side);
  table.add("side_offset", side_at).add("residual_ratio", ratio).add("samples", samples);
  return table;
}

}  // namespace pipeline::mocap
