#include "series_spring.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pipeline::fem {

SpringBalance balance_series_spring(const std::string& what, const std::function<double(double)>& imbalance,
                                    double at_zero, double limit, double first, double tolerance, int max_solves) {
  if (!(limit > 0) || !(first > 0) || !(tolerance > 0) || max_solves < 1)
    throw Error(fmt::format("{}: the series spring needs a positive travel limit ({} m), first travel ({} m) and "
                            "tolerance ({} N), and at least one solve ({})",
                            what, limit, first, tolerance, max_solves));
  SpringBalance b;
  std::string history;
  auto evaluate = [&](double travel) {
    if (b.solves >= max_solves)
      throw Error(fmt::format("{}: the arm's spring and the object did not balance within {} solves (travel in m: "
                              "imbalance in N, tolerance {:.3g} N): {}",
                              what, max_solves, tolerance, history));
    ++b.solves;
    b.travel = travel;
    b.imbalance = imbalance(travel);
    history += fmt::format("{}{:.4g}: {:.4g}", history.empty() ? "" : ", ", travel, b.imbalance);
    return std::abs(b.imbalance) <= tolerance;
  };
  if (at_zero >= -tolerance) {  // balanced (or pushed back) from the start
    evaluate(0);
    return b;
  }
  // Bracket: grow the travel until the object resists more than the spring pulls.
  double lo = 0, g_lo = at_zero, hi = std::min(first, limit);
  for (;;) {
    if (evaluate(hi)) return b;
    if (b.imbalance > 0) break;
    if (hi >= limit)
      throw Error(fmt::format("{}: even the whole travel ({} m) meets less resistance than the arm's spring pulls "
                              "(imbalance {:.3g} N)",
                              what, limit, b.imbalance));
    lo = hi, g_lo = b.imbalance;
    hi = std::min(2 * hi, limit);
  }
  double g_hi = b.imbalance;
  int kept = 0;  // which end the last two steps kept (-1 lo, +1 hi), for Illinois' halving
  for (;;) {
    double t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    if (!(t > lo && t < hi)) t = (lo + hi) / 2;
    if (evaluate(t)) return b;
    if (b.imbalance < 0) {
      lo = t, g_lo = b.imbalance;
      if (kept == +1) g_hi /= 2;
      kept = +1;
    } else {
      hi = t, g_hi = b.imbalance;
      if (kept == -1) g_lo /= 2;
      kept = -1;
    }
  }
}

}  // namespace pipeline::fem
