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
  const Eigen::MatrixXd z_train = normalisation.apply(robot_train);
  const InputRange range = InputRange::fit(z_train);
  const bool clamp = options.clamp_to_training_range;
  const torch::Tensor x_train = to_tensor(z_train);
  const torch::Tensor y_train = to_tensor(code_train);
  const Eigen::MatrixXd z_validation = normalisation.apply(robot_validation);
  const torch::Tensor x_validation = to_tensor(clamp ? range.apply(z_validation) : z_validation);
  const torch::Tensor y_validation = to_tensor(code_validation);

  if (options.wrench_noise.size() > 0 && options.wrench_noise.size() != 6)
    throw Error(fmt::format("{}: wrench noise has {} values, expected 6 (Fx..Tz)", what, options.wrench_noise.size()));
  // The noise in standardised units; the gripper reading gets none.
  Eigen::RowVectorXd noise = Eigen::RowVectorXd::Zero(kRobotStateSize);
  if (options.wrench_noise.size() == 6) noise.head(6) = options.wrench_noise.array() / normalisation.std.head(6).array();
  const bool noisy = noise.maxCoeff() > 0;
  const torch::Tensor noise_scale = to_tensor(noise);
  const BatchLoss batch_loss = [&](const torch::Tensor& batch) {
    torch::Tensor x = x_train.index_select(0, batch);
    if (noisy) x = x + noise_scale * torch::randn(x.sizes(), generator, torch::kFloat32);
    return torch::mse_loss(mapping->forward(x), y_train.index_select(0, batch));
  };
  const ValidationLoss validation_loss = [&] {
    torch::NoGradGuard no_grad;
    return torch::mse_loss(mapping->forward(x_validation), y_validation).item<double>();
  };
  EmbodimentResult result;
  result.curve = fit(*mapping, x_train.size(0), batch_loss, validation_loss, options.training, generator, on_epoch);

  torch::jit::Module module("__torch__.pipe.EmbodimentMapping");
  normalisation.register_buffers(module, "input");
  if (clamp) range.register_buffers(module, "input");
  const std::string clamp_line = clamp ? "    x = torch.min(torch.max(x, self.input_low), self.input_high)\n" : "";
  module.define(fmt::format(R"(
def forward(self, x):
    x = (x - self.input_mean) / self.input_std
{}{}    return x
)",
                            clamp_line, script_mlp(module, mapping, "mapping", "x")));
  result.network.torchscript = save_module(module);
  result.network.description = {
      {"architecture", kEmbodimentArchitecture},
      {"input", kRobotStateSize},
      {"input_features", {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "gripper"}},
      {"embedding", embedding},
      {"hidden", options.hidden},
      {"activation", options.activation},
      {"normalisation", normalisation.to_json()},
      {"clamped_to_training_range", clamp},
      {"wrench_noise", std::vector<double>(options.wrench_noise.data(), options.wrench_noise.data() + options.wrench_noise.size())},
      {"training",
       {{"seed", options.seed},
        {"epochs", result.curve.train.size()},
        {"best_epoch", result.curve.best_epoch + 1},
        {"best_validation_loss", result.curve.best_validation()}}}};
  if (clamp) result.network.description["training_range"] = range.to_json();
  return result;
}

Eigen::RowVectorXd bias_spread(const RobotSamples& robot) {
  const int move = action_index("move", "bias_spread");
  std::map<int, std::vector<Eigen::Index>> cells;
  for (size_t i = 0; i < robot.size(); ++i)
    if (robot.current[i] == move) cells[robot.next[i]].push_back(static_cast<Eigen::Index>(i));
  Eigen::RowVectorXd sum_squares = Eigen::RowVectorXd::Zero(6);
  Eigen::Index degrees = 0;
  for (const auto& [next, rows] : cells) {
    if (rows.size() < 2) continue;
    Eigen::MatrixXd wrench(static_cast<Eigen::Index>(rows.size()), 6);
    for (size_t k = 0; k < rows.size(); ++k) wrench.row(static_cast<Eigen::Index>(k)) = robot.post.row(rows[k]).head(6);
    sum_squares += (wrench.rowwise() - wrench.colwise().mean()).array().square().colwise().sum().matrix();
    degrees += wrench.rows() - 1;
  }
  if (degrees == 0) throw Error("bias_spread: no two robot samples after 'move' share a next action");
  return (sum_squares / static_cast<double>(degrees)).cwiseSqrt();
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
