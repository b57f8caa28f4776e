#include "eta.h"

#include <algorithm>

namespace pipeline {
inline namespace v0 {

void EtaEstimator::observe(double elapsed, double fraction) {
  if (!reports_.empty() && elapsed <= reports_.back().first) return;  // out of order, or a repeat
  reports_.emplace_back(elapsed, std::clamp(fraction, 0.0, 1.0));
  while (reports_.size() > 2 && reports_[1].first <= elapsed - window_) reports_.pop_front();
}

std::optional<double> EtaEstimator::remaining(double elapsed) const {
  if (reports_.size() < 2) return std::nullopt;
  double mean_t = 0, mean_f = 0;
  for (const auto& [t, f] : reports_) {
    mean_t += t;
    mean_f += f;
  }
  const double n = static_cast<double>(reports_.size());
  mean_t /= n;
  mean_f /= n;
  double covariance = 0, variance = 0;
  for (const auto& [t, f] : reports_) {
    covariance += (t - mean_t) * (f - mean_f);
    variance += (t - mean_t) * (t - mean_t);
  }
  const double pace = covariance / variance;  // fraction per second
  if (!(pace > 0)) return std::nullopt;
  const auto& [t_last, f_last] = reports_.back();
  return std::max(0.0, (1 - f_last) / pace - (elapsed - t_last));
}

bool EtaEstimator::is_guess() const {
  return reports_.empty() || reports_.back().second < min_fraction_ || reports_.back().first < min_seconds_;
}

}  // namespace v0
}  // namespace pipeline
