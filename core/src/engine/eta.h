// A stage's remaining time from its progress reports, for the progress display.
//
// The plain estimate elapsed * (1 - f) / f averages the pace over the whole run: after a slow
// first epoch it stays too long for as long again, and it swings with every change of pace (it
// read 79 and then 25 minutes for one long stage). This one takes the pace of the last `window`
// seconds (the least-squares slope of the reports), which is exact once the window has passed
// a change, and says when it is only a guess: before `min_fraction` of the work or `min_seconds`.
#pragma once

#include <deque>
#include <optional>
#include <utility>

namespace pipeline {
inline namespace v0 {

class EtaEstimator {
 public:
  explicit EtaEstimator(double window = 60, double min_fraction = 0.05, double min_seconds = 10)
      : window_(window), min_fraction_(min_fraction), min_seconds_(min_seconds) {}

  // A progress report: `fraction` of the work done `elapsed` seconds after the start.
  void observe(double elapsed, double fraction);
  // Seconds left at `elapsed`; nothing before two reports show progress.
  std::optional<double> remaining(double elapsed) const;
  bool is_guess() const;

 private:
  double window_, min_fraction_, min_seconds_;
  std::deque<std::pair<double, double>> reports_;  // (elapsed, fraction), oldest first
};

}  // namespace v0
}  // namespace pipeline
