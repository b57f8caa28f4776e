#include "embodiment.h"

#include "actions.h"
#include "autoencoder.h"
#include "mlp.h"
#include "normalisation.h"
#include "torchscript.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <map>
#include <random>

namespace pipeline::nn {

EmbodimentResult train_embodiment(const Eigen::MatrixXd& robot_train, const Eigen::MatrixXd& code_train,
                                  const Eigen::MatrixXd& robot_validation, const Eigen::MatrixXd& code_validation,
                                  const EmbodimentOptions& options, const EpochCallback& on_epoch) {
  const std::string what = "embodiment training";
  check_input(robot_train, kRobotStateSize, what, "training robot states");
  check_input(robot_validation, kRobotStateSize, what, "validation robot states");
  const int64_t embedding = code_train.cols();
  check_input(code_train, embedding, what, "training codes");
  check_input(code_validation, embedding, what, "validation codes");
  if (robot_train.rows() != code_train.rows() || robot_validation.rows() != code_validation.rows())
    throw Error(fmt::format("{}: robot states and human codes have different row counts", what));

  std::vector<int64_t> sizes = {kRobotStateSize};
  sizes.insert(sizes.end(), options.hidden.begin(), options.hidden.end());
  sizes.push_back(embedding);
  at::Generator generator = make_generator(options.seed);
  Mlp mapping(sizes, parse_activation(options.activation), Activation::Identity);
  mapping->initialise(generator);

  const Normalisation normalisation = Normalisation::fit(robot_train);
  const torch::Tensor x_train = to_tensor(normalisation.apply(robot_train));
  const torch::Tensor y_train = to_tensor(code_train);
  const torch::Tensor x_validation = to_tensor(normalisation.apply(robot_validation));
  const torch::Tensor y_validation = to_tensor(code_validation);

  const BatchLoss batch_loss = [&](const torch::Tensor& batch) {
    return torch::mse_loss(mapping->forward(x_train.index_select(0, batch)), y_train.index_select(0, batch));
  };
  const ValidationLoss validation_loss = [&] {
    torch::NoGradGuard no_grad;
    return torch::mse_loss(mapping->forward(x_validation), y_validation).item<double>();
  };
  EmbodimentResult result;
  result.curve = fit(*mapping, x_train.size(0), batch_loss, validation_loss, options.training, generator, on_epoch);

  torch::jit::Module module("__torch__.pipe.EmbodimentMapping");
  normalisation.register_buffers(module, "input");
  module.define(fmt::format(R"(
def forward(self, x):
    x = (x - self.input_mean) / self.input_std
{}    return x
)",
                            script_mlp(module, mapping, "mapping", "x")));
  result.network.torchscript = save_module(module);
  result.network.description = {
      {"architecture", kEmbodimentArchitecture},
      {"input", kRobotStateSize},
      {"input_features", {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"}},
      {"embedding", embedding},
      {"hidden", options.hidden},
      {"activation", options.activation},
      {"normalisation", normalisation.to_json()},
      {"training",
       {{"seed", options.seed},
        {"epochs", result.curve.train.size()},
        {"best_epoch", result.curve.best_epoch + 1},
        {"best_validation_loss", result.curve.best_validation()}}}};
  return result;
}

Embodiment::Embodiment(const TorchScriptNetwork& network, const std::string& what)
    : module_(load_module(network, kEmbodimentArchitecture, {"forward"}, what)),
      embedding_(description_size(network, "embedding", what)),
      what_(what) {
  if (description_size(network, "input", what) != kRobotStateSize)
    throw Error(fmt::format("{}: the mapping takes {} robot features, expected {}", what,
                            description_size(network, "input", what), kRobotStateSize));
}

Eigen::MatrixXd Embodiment::map(const Eigen::MatrixXd& robot_states) const {
  check_input(robot_states, kRobotStateSize, what_, "robot states");
  torch::InferenceMode guard;
  return to_eigen(module_.forward({to_tensor(robot_states)}).toTensor());
}

Pairing pair_robot_with_human(const RobotSamples& robot, const std::vector<int>& human_current,
                              const std::vector<int>& human_next, uint64_t seed) {
  using Cell = std::pair<int, int>;
  std::map<Cell, std::vector<int64_t>> robot_cells, human_cells;
  for (size_t i = 0; i < robot.size(); ++i)
    robot_cells[{robot.current[i], robot.next[i]}].push_back(static_cast<int64_t>(i));
  for (size_t i = 0; i < human_current.size(); ++i)
    human_cells[{human_current[i], human_next[i]}].push_back(static_cast<int64_t>(i));

  std::mt19937_64 rng(seed);
  const auto shuffle = [&](std::vector<int64_t>& v) {
    for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng() % i]);
  };
  const auto& names = action_vocabulary();
  Pairing pairing;
  for (auto& [cell, robots] : robot_cells) {
    auto it = human_cells.find(cell);
    if (it == human_cells.end()) {
      pairing.unmatched.push_back(fmt::format("{} -> {} ({} robot samples)", names[static_cast<size_t>(cell.first)],
                                              names[static_cast<size_t>(cell.second)], robots.size()));
      pairing.dropped_robot += robots.size();
      continue;
    }
    std::vector<int64_t> humans = it->second;
    shuffle(robots);
    shuffle(humans);
    const size_t n = std::min(robots.size(), humans.size());
    pairing.robot.insert(pairing.robot.end(), robots.begin(), robots.begin() + static_cast<std::ptrdiff_t>(n));
    pairing.human.insert(pairing.human.end(), humans.begin(), humans.begin() + static_cast<std::ptrdiff_t>(n));
    pairing.dropped_robot += robots.size() - n;
  }
  return pairing;
}

}  // namespace pipeline::nn
