// qlearn.hoi_units: per demonstration, its sequence of hoi units, the grammar's corpus.
#pragma once

#include <pipe/context.h>
#include <pipe/stage.h>
#include <pipe/vocab/decision_problem.h>
#include <pipe/vocab/hoi.h>

namespace pipeline::qlearn {

struct HoiUnitsStage : Stage {
  HoiUnitsStage()
      : Stage("qlearn.hoi_units",
              "Infers hoi units from learned action values (mirroring paper, section 3.1, 'Inference'): for each "
              "demonstration that reaches the goal, the ordered units (s_i, l*, s_{i+1}) with F_k of l*. In mode "
              "'demonstrated' every state change the demonstration shows gets l* = argmax_k Q(s_i, l_k) over the "
              "force types observed to cause that change; in mode 'greedy' the units follow the greedy policy from "
              "the demonstration's start state. These sequences are the corpus for grammar induction.") {}
  Input<DecisionProblem> problem = input<DecisionProblem>("problem", "The decision problem.");
  Input<QTable> q_table = input<QTable>("q_table", "Action values from qlearn.q_learning or qlearn.value_iteration.");
  Output<HoiSequences> hoi = output<HoiSequences>("hoi", "Per successful demonstration, its hoi units.");
  Param<std::string> mode = param("mode", "demonstrated", "demonstrated or greedy (see above).")
                                .choices({"demonstrated", "greedy"});
  Param<bool> keep_unchanged =
      param("keep_unchanged", false, "Also emit units whose state does not change (s_i = s_{i+1}), with the demonstrated force type (grasping, pressing).");

  void run(Context& ctx) const override;
};

}  // namespace pipeline::qlearn
