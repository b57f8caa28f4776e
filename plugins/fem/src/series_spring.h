// The balance of a displacement-controlled spring in series with a simulated object: the arm is
// commanded a travel, the gripper moves only `travel`, and the arm's spring, stretched by the
// difference, carries what the object resists. `imbalance(travel)` runs the simulation to that
// travel and returns the object's resistance along the motion minus the spring's force; it
// increases with travel, and the balance lies in [0, limit] (for a command, the command). Found by
// bracketing (doubling from `first`) and the Illinois variant of regula falsi, which keeps a
// bracket (so cannot diverge) yet converges superlinearly even where the resistance is nearly
// flat and then steep, as a contact that first has to close is.
#pragma once

#include <functional>
#include <string>

namespace pipeline::fem {

struct SpringBalance {
  double travel = 0;     // m
  double imbalance = 0;  // N, at travel; within the tolerance
  int solves = 0;        // calls of imbalance()
};

// `at_zero` is imbalance(0) already known (e.g. the object's resistance at the start minus the
// spring's full force). The last call of imbalance() is at the returned travel, so the
// simulation's state is that of the balance. Throws pipeline::Error naming `what` if no travel in
// [0, limit] meets |imbalance| <= tolerance within max_solves calls.
SpringBalance balance_series_spring(const std::string& what, const std::function<double(double)>& imbalance,
                                    double at_zero, double limit, double first, double tolerance, int max_solves);

}  // namespace pipeline::fem
