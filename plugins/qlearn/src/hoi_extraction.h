// Inference of hoi units (mirroring paper, section 3.1, "Inference"): the force type the learned
// values associate with each state change, l* = argmax_k Q(s_i, l_k), as (s_i, l*, s_{i+1}, F_k).
#pragma once

#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/hoi.h>

#include <string>
#include <vector>

namespace pipeline::qlearn {

enum class HoiMode {
  // Every state change a successful demonstration shows, labelled with the best force type
  // among those observed to cause that change: argmax over {k : T(s_i, l_k) = s_{i+1}} of Q.
  DemonstratedChanges,
  // The greedy policy's roll-out from each successful demonstration's start state.
  GreedyRollout,
};

struct HoiOptions {
  HoiMode mode = HoiMode::DemonstratedChanges;
  bool keep_unchanged = false;  // also emit units whose state does not change (s_i == s_{i+1})
};

struct HoiResult {
  HoiSequences sequences;
  std::vector<std::string> warnings;
};

// Throws pipeline::Error when the Q-table does not fit the problem or no demonstration reaches the
// goal.
HoiResult extract_hoi_units(const DecisionProblem& problem, const QTable& table, const HoiOptions& options);

}  // namespace pipeline::qlearn
