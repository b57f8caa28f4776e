#include "resample.h"

#include <pipe/error.h>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipeline::rosbridge {

Interpolation parse_interpolation(const std::string& name) {
  if (name == "linear") return Interpolation::linear;
  if (name == "nearest") return Interpolation::nearest;
  throw Error(fmt::format("unknown resampling method '{}' (expected linear or nearest)", name));
}

namespace {

Eigen::RowVectorXd interpolate(const SampleStream& s, size_t i, double u) {
  const Eigen::RowVectorXd a = s.values.row(static_cast<Eigen::Index>(i)), b = s.values.row(static_cast<Eigen::Index>(i + 1));
  if (!s.quaternions) return (1 - u) * a + u * b;
  Eigen::RowVectorXd out(a.size());
  for (Eigen::Index c = 0; c + 3 < a.size(); c += 4) {
    const Eigen::Quaterniond qa(a(c), a(c + 1), a(c + 2), a(c + 3)), qb(b(c), b(c + 1), b(c + 2), b(c + 3));
    Eigen::Quaterniond q = qa.slerp(u, qb);  // the shorter arc; keeps the samples' norm
    // q and -q are one rotation, and the shorter arc may end at -qb: keep the sign of the nearer
    // sample, so that a tick next to a sample reads that sample.
    const Eigen::Quaterniond& nearer = u > 0.5 ? qb : qa;
    if (q.dot(nearer) < 0) q.coeffs() = -q.coeffs();
    out.segment<4>(c) << q.w(), q.x(), q.y(), q.z();
  }
  return out;
}

}  // namespace

Resampled resample(const std::vector<SampleStream>& streams, const ResampleOptions& o, const std::string& where) {
  if (streams.empty()) throw Error(fmt::format("{}: nothing to resample", where));
  if (!(o.rate > 0) || !std::isfinite(o.rate)) throw Error(fmt::format("{}: resampling rate {} Hz is not positive", where, o.rate));
  double start = -std::numeric_limits<double>::infinity(), end = std::numeric_limits<double>::infinity();
  Resampled out;
  for (const SampleStream& s : streams) {
    if (s.time.empty()) throw Error(fmt::format("{}: topic '{}' has no messages", where, s.name));
    if (s.values.rows() != static_cast<Eigen::Index>(s.time.size()))
      throw Error(fmt::format("{}: topic '{}': {} times but {} rows", where, s.name, s.time.size(), s.values.rows()));
    for (size_t i = 1; i < s.time.size(); ++i)
      if (!(s.time[i - 1] < s.time[i]))
        throw Error(fmt::format("{}: topic '{}': messages {} and {} both at {:.9f} s", where, s.name, i - 1, i, s.time[i]));
    start = std::max(start, s.time.front());
    end = std::min(end, s.time.back());
    const double span = s.time.back() - s.time.front();
    out.report.input_rate.push_back(span > 0 ? static_cast<double>(s.time.size() - 1) / span : 0.0);
  }
  if (end < start) {
    std::vector<std::string> spans;
    for (const SampleStream& s : streams) spans.push_back(fmt::format("'{}' {:.3f}..{:.3f} s", s.name, s.time.front(), s.time.back()));
    throw Error(fmt::format("{}: the streams do not overlap in time: {}", where, fmt::join(spans, ", ")));
  }

  // A tick within a nanosecond of the end still counts (bag times are whole nanoseconds).
  const auto ticks = static_cast<size_t>(std::floor((end - start) * o.rate + 1e-9 * o.rate)) + 1;
  out.report.ticks = ticks;
  std::vector<size_t> cursor(streams.size(), 0);
  std::vector<double> kept_time;
  std::vector<std::vector<Eigen::RowVectorXd>> rows(streams.size());
  double skew_sum = 0;
  for (size_t k = 0; k < ticks; ++k) {
    const double t = start + static_cast<double>(k) / o.rate;
    std::vector<Eigen::RowVectorXd> frame(streams.size());
    double nearest_min = std::numeric_limits<double>::infinity(), nearest_max = -nearest_min;
    bool in_gap = false;
    for (size_t j = 0; j < streams.size(); ++j) {
      const SampleStream& s = streams[j];
      size_t& i = cursor[j];
      while (i + 1 < s.time.size() && s.time[i + 1] <= t) ++i;
      double nearest = s.time[i];
      if (i + 1 == s.time.size() || s.time[i] == t) {
        frame[j] = s.values.row(static_cast<Eigen::Index>(i));
      } else {
        const double gap = s.time[i + 1] - s.time[i];
        if (gap > o.max_gap) {
          in_gap = true;
          break;
        }
        const double u = (t - s.time[i]) / gap;
        if (u > 0.5) nearest = s.time[i + 1];
        if (o.method == Interpolation::nearest)
          frame[j] = s.values.row(static_cast<Eigen::Index>(u > 0.5 ? i + 1 : i));
        else
          frame[j] = interpolate(s, i, u);
      }
      nearest_min = std::min(nearest_min, nearest);
      nearest_max = std::max(nearest_max, nearest);
    }
    if (in_gap) {
      ++out.report.dropped;
      continue;
    }
    kept_time.push_back(t);
    for (size_t j = 0; j < streams.size(); ++j) rows[j].push_back(std::move(frame[j]));
    const double skew = nearest_max - nearest_min;
    skew_sum += skew;
    out.report.skew_max = std::max(out.report.skew_max, skew);
  }
  if (kept_time.empty())
    throw Error(fmt::format("{}: every one of the {} ticks at {} Hz falls into a gap longer than {} s", where, ticks, o.rate,
                            o.max_gap));
  const auto n = static_cast<Eigen::Index>(kept_time.size());
  out.time = Eigen::Map<const Eigen::VectorXd>(kept_time.data(), n);
  for (size_t j = 0; j < streams.size(); ++j) {
    Eigen::MatrixXd m(n, streams[j].values.cols());
    for (Eigen::Index r = 0; r < n; ++r) m.row(r) = rows[j][static_cast<size_t>(r)];
    out.values.push_back(std::move(m));
  }
  out.report.skew_mean = skew_sum / static_cast<double>(n);
  return out;
}

}  // namespace pipeline::rosbridge
