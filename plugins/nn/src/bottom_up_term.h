// The bottom-up term p(a_{k+1} | a_k, f_k) the robot planner calls each step (feeling-the-force
// paper, eq. 5 and section IV-C): the robot's observation goes through the embodiment mapping
// into the human embedding, and the planner turns it and the current action into a
// distribution over the next action.
#pragma once

#include "embodiment.h"
#include "planner.h"

#include <pipe/vocab/planning.h>

namespace pipeline::nn {

class NeuralBottomUpTerm final : public BottomUpTerm {
 public:
  // Throws pipeline::Error when the mapping's output and the planner's input sizes differ.
  NeuralBottomUpTerm(const TorchScriptNetwork& planner, const TorchScriptNetwork& mapping);
  // observation: Fx, Fy, Fz, Tx, Ty, Tz (N, N m) and the gripper reading (0..255) as recorded
  // in robot/*.csv. Unknown actions, a wrong size or non-finite values throw pipeline::Error.
  Distribution next(const Eigen::VectorXd& observation, const std::string& current_action) const override;

  const TorchScriptNetwork& planner_network() const { return planner_network_; }
  const TorchScriptNetwork& mapping_network() const { return mapping_network_; }

 private:
  // The archives as trained, so that a saved term holds the bytes that were loaded.
  TorchScriptNetwork planner_network_, mapping_network_;
  Planner planner_;
  Embodiment mapping_;
};

}  // namespace pipeline::nn
