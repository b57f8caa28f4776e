#include "workflow.h"

#include <pipe/error.h>

namespace pipeline::nn {

Eigen::MatrixXd autoencoder_rows(const HumanSamples& human, const std::vector<int64_t>& windows, bool include_pre) {
  const Eigen::MatrixXd post = select_rows(human.post, windows);
  if (!include_pre) return post;
  Eigen::MatrixXd rows(2 * post.rows(), post.cols());
  rows << select_rows(human.pre, windows), post;
  return rows;
}

PlannerSamples planner_samples(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& windows) {
  return {autoencoder.encode(select_rows(human.post, windows)), select(human.current, windows),
          select(human.next, windows)};
}

EmbodimentData embodiment_data(const Autoencoder& autoencoder, const HumanSamples& human,
                               const std::vector<int64_t>& human_windows, const RobotSamples& robot,
                               double test_fraction, double validation_fraction, uint64_t seed) {
  EmbodimentData d;
  const std::vector<int> current = select(human.current, human_windows), next = select(human.next, human_windows);
  d.pairing = pair_robot_with_human(robot, current, next, seed);
  if (d.pairing.robot.empty()) throw Error("no robot sample shares an (action, next action) with a human window");
  const Eigen::MatrixXd codes = autoencoder.encode(select_rows(human.post, human_windows));
  d.robot = select_rows(robot.post, d.pairing.robot);
  d.code = select_rows(codes, d.pairing.human);
  d.current = select(robot.current, d.pairing.robot);
  d.next = select(robot.next, d.pairing.robot);
  d.split = split_indices(d.pairing.robot.size(), test_fraction, validation_fraction, seed + 1);
  return d;
}

}  // namespace pipeline::nn
