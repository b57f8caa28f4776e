#include "bottom_up_term.h"

#include "actions.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::nn {

NeuralBottomUpTerm::NeuralBottomUpTerm(const TorchScriptNetwork& planner, const TorchScriptNetwork& mapping)
    : planner_network_(planner),
      mapping_network_(mapping),
      planner_(planner, "bottom-up term: planner"),
      mapping_(mapping, "bottom-up term: embodiment mapping") {
  if (planner_.embedding_size() != mapping_.embedding_size())
    throw Error(fmt::format("bottom-up term: the mapping lands in a {}-d embedding, the planner reads {}-d codes",
                            mapping_.embedding_size(), planner_.embedding_size()));
}

Distribution NeuralBottomUpTerm::next(const Eigen::VectorXd& observation, const std::string& current_action) const {
  if (observation.size() != kRobotStateSize)
    throw Error(fmt::format("bottom-up term: the observation has {} values, expected {} (Fx, Fy, Fz, Tx, Ty, Tz, gripper)",
                            observation.size(), kRobotStateSize));
  const int current = action_index(current_action, "bottom-up term: current action");
  const Eigen::MatrixXd code = mapping_.map(observation.transpose());
  const Eigen::MatrixXd p = planner_.probabilities(code, {current});
  Distribution d;
  for (size_t a = 0; a < planner_.actions().size(); ++a) d.probabilities[planner_.actions()[a]] = p(0, static_cast<Eigen::Index>(a));
  return d;
}

}  // namespace pipeline::nn
