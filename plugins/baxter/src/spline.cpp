#include "spline.h"

#include <pipe/error.h>

#include <algorithm>

namespace pipeline::baxter {

CubicSpline::CubicSpline(std::vector<double> times, Eigen::MatrixXd points) : t_(std::move(times)), y_(std::move(points)) {
  const size_t n = t_.size();
  if (n < 2 || static_cast<Eigen::Index>(n) != y_.rows()) throw Error("spline: need at least two via points, one per time");
  for (size_t i = 1; i < n; ++i)
    if (!(t_[i] > t_[i - 1])) throw Error("spline: via point times must increase");
  // Clamped cubic spline: solve the tridiagonal system for the second derivatives M_i with
  // first derivative 0 at both ends (Thomas algorithm, one right-hand side per joint).
  std::vector<double> a(n), b(n), c(n);
  Eigen::MatrixXd d(static_cast<Eigen::Index>(n), y_.cols());
  auto h = [&](size_t i) { return t_[i + 1] - t_[i]; };
  b[0] = h(0) / 3;
  c[0] = h(0) / 6;
  d.row(0) = (y_.row(1) - y_.row(0)) / h(0);
  for (size_t i = 1; i + 1 < n; ++i) {
    a[i] = h(i - 1) / 6;
    b[i] = (h(i - 1) + h(i)) / 3;
    c[i] = h(i) / 6;
    d.row(static_cast<Eigen::Index>(i)) = (y_.row(static_cast<Eigen::Index>(i + 1)) - y_.row(static_cast<Eigen::Index>(i))) / h(i) -
                                          (y_.row(static_cast<Eigen::Index>(i)) - y_.row(static_cast<Eigen::Index>(i - 1))) / h(i - 1);
  }
  a[n - 1] = h(n - 2) / 6;
  b[n - 1] = h(n - 2) / 3;
  d.row(static_cast<Eigen::Index>(n - 1)) = -(y_.row(static_cast<Eigen::Index>(n - 1)) - y_.row(static_cast<Eigen::Index>(n - 2))) / h(n - 2);
  for (size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d.row(static_cast<Eigen::Index>(i)) -= w * d.row(static_cast<Eigen::Index>(i - 1));
  }
  m_.resize(static_cast<Eigen::Index>(n), y_.cols());
  m_.row(static_cast<Eigen::Index>(n - 1)) = d.row(static_cast<Eigen::Index>(n - 1)) / b[n - 1];
  for (size_t i = n - 1; i-- > 0;)
    m_.row(static_cast<Eigen::Index>(i)) = (d.row(static_cast<Eigen::Index>(i)) - c[i] * m_.row(static_cast<Eigen::Index>(i + 1))) / b[i];
}

size_t CubicSpline::segment(double t) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  size_t i = it == t_.begin() ? 0 : static_cast<size_t>(it - t_.begin()) - 1;
  return std::min(i, t_.size() - 2);
}

Eigen::VectorXd CubicSpline::position(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const size_t i = segment(t);
  const auto r = static_cast<Eigen::Index>(i);
  const double h = t_[i + 1] - t_[i], A = (t_[i + 1] - t) / h, B = (t - t_[i]) / h;
  return (A * y_.row(r) + B * y_.row(r + 1) + ((A * A * A - A) * m_.row(r) + (B * B * B - B) * m_.row(r + 1)) * h * h / 6).transpose();
}

Eigen::VectorXd CubicSpline::velocity(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const size_t i = segment(t);
  const auto r = static_cast<Eigen::Index>(i);
  const double h = t_[i + 1] - t_[i], A = (t_[i + 1] - t) / h, B = (t - t_[i]) / h;
  return ((y_.row(r + 1) - y_.row(r)) / h + (-(3 * A * A - 1) * m_.row(r) + (3 * B * B - 1) * m_.row(r + 1)) * h / 6).transpose();
}

Eigen::VectorXd CubicSpline::acceleration(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const size_t i = segment(t);
  const auto r = static_cast<Eigen::Index>(i);
  const double h = t_[i + 1] - t_[i], A = (t_[i + 1] - t) / h, B = (t - t_[i]) / h;
  return (A * m_.row(r) + B * m_.row(r + 1)).transpose();
}

}  // namespace pipeline::baxter
