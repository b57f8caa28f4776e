// The progress display's time estimate.
#include "engine/eta.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using pipeline::EtaEstimator;

TEST(Eta, NothingBeforeProgressThenTheRemainingTimeOfASteadyPace) {
  EtaEstimator idle;
  idle.observe(0.5, 0);
  idle.observe(1.0, 0);
  EXPECT_FALSE(idle.remaining(1.0)) << "no progress yet";
  EtaEstimator eta;  // a 100 s stage
  eta.observe(0.5, 0.005);
  EXPECT_FALSE(eta.remaining(0.5)) << "one report";
  for (double t = 1; t <= 50; t += 0.5) eta.observe(t, t / 100);
  ASSERT_TRUE(eta.remaining(50));
  EXPECT_NEAR(*eta.remaining(50), 50, 1e-9);
  EXPECT_NEAR(*eta.remaining(60), 40, 1e-9) << "between reports the clock runs on";
  EXPECT_FALSE(eta.is_guess());
  EtaEstimator early;
  early.observe(0.5, 0.005);
  early.observe(1, 0.01);
  EXPECT_TRUE(early.is_guess()) << "1 % after 1 s";
  early.observe(0.7, 0.5);  // a report from the past is ignored
  EXPECT_NEAR(*early.remaining(1), 99, 1e-9);
}

// A stage that does its first 10 % in 100 s and the rest ten times faster (a slow first epoch,
// or a machine that became free), done at 190 s. The plain estimate, the pace averaged over the
// whole run, says 100 s at 150 s (truth 40) and jumps 83 s between two reports; this one is
// exact once its window has passed the change, and jumps less.
TEST(Eta, AChangeOfPaceIsFollowedWithinTheWindow) {
  auto fraction = [](double t) { return t <= 100 ? 0.001 * t : 0.1 + 0.01 * (t - 100); };
  EtaEstimator eta(60);
  double worst_plain = 0, worst = 0, previous_plain = 0, previous = 0;
  for (double t = 1; t <= 185; t += 1) {
    const double f = fraction(t);
    eta.observe(t, f);
    const double plain = t * (1 - f) / f, estimate = *eta.remaining(t);
    if (t > 100) {
      worst_plain = std::max(worst_plain, std::abs(plain - previous_plain));
      worst = std::max(worst, std::abs(estimate - previous));
    }
    if (t >= 160) {
      EXPECT_NEAR(estimate, 190 - t, 1e-6) << "at " << t << " s";
    }
    if (t == 150) {
      EXPECT_NEAR(plain, 100, 1e-9) << "the plain estimate, for comparison (truth 40 s)";
    }
    previous_plain = plain;
    previous = estimate;
  }
  EXPECT_LT(worst, worst_plain) << "largest change between reports: " << worst << " s against " << worst_plain << " s";
}
