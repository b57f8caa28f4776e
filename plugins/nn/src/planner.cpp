#include "planner.h"

#include "actions.h"
#include "autoencoder.h"
#include "mlp.h"
#include "normalisation.h"
#include "torchscript.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::nn {

namespace {

int64_t action_count() { return static_cast<int64_t>(action_vocabulary().size()); }

void check_samples(const PlannerSamples& s, const char* which) {
  const auto n = static_cast<size_t>(s.codes.rows());
  if (s.current.size() != n || s.next.size() != n)
    throw Error(fmt::format("planner training: {} set has {} codes, {} current and {} next labels", which, n,
                            s.current.size(), s.next.size()));
  for (size_t i = 0; i < n; ++i)
    if (s.current[i] < 0 || s.current[i] >= action_count() || s.next[i] < 0 || s.next[i] >= action_count())
      throw Error(fmt::format("planner training: {} sample {} has an action index outside 0..{}", which, i,
                              action_count() - 1));
}

// The one-hot current action standardised like the codes, on the training rows. Left as 0/1 beside
// standardised codes, an action's column would have the spread of its frequency (0.2 for an action
// of 5 % of the windows), so early stopping and any L2 penalty would shrink the weight that says
// "this action comes next after that one" several times more than a code's weight of the same
// effect; the current action is the strongest single predictor (its prior alone scores 0.66).
Normalisation fit_current_normalisation(const std::vector<int>& current) {
  return Normalisation::fit(to_eigen(one_hot(current, action_count())));
}

TorchScriptNetwork export_planner(const Mlp& next_head, const Mlp& current_head, const Normalisation& normalisation,
                                  const Normalisation& current_normalisation, const PlannerOptions& options,
                                  const LossCurve& curve) {
  torch::jit::Module module("__torch__.pipe.NextActionPlanner");
  normalisation.register_buffers(module, "code");
  current_normalisation.register_buffers(module, "current");
  const std::string next_body = script_mlp(module, next_head, "next", "x");
  std::string source = fmt::format(R"(
def forward(self, code, current):
    x = torch.cat([(code - self.code_mean) / self.code_std, (current - self.current_mean) / self.current_std], 1)
{}    return x

def probabilities(self, code, current):
    return torch.softmax(self.forward(code, current), 1)
)",
                                   next_body);
  if (current_head)
    source += fmt::format(R"(
def current_action(self, code):
    x = (code - self.code_mean) / self.code_std
{}    return torch.softmax(x, 1)
)",
                          script_mlp(module, current_head, "current", "x"));
  module.define(source);
  TorchScriptNetwork network;
  network.torchscript = save_module(module);
  network.description = {
      {"architecture", kPlannerArchitecture},
      {"embedding", normalisation.mean.size()},
      {"actions", action_vocabulary()},
      {"hidden", options.hidden},
      {"activation", options.activation},
      {"predict_current", static_cast<bool>(current_head)},
      {"normalisation", normalisation.to_json()},
      {"current_normalisation", current_normalisation.to_json()},
      {"training",
       {{"seed", options.seed},
        {"epochs", curve.train.size()},
        {"best_epoch", curve.best_epoch + 1},
        {"best_validation_loss", curve.best_validation()}}}};
  return network;
}

}  // namespace

std::vector<int> argmax_rows(const Eigen::MatrixXd& m) {
  std::vector<int> out(static_cast<size_t>(m.rows()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Eigen::Index best = 0;
    m.row(r).maxCoeff(&best);
    out[static_cast<size_t>(r)] = static_cast<int>(best);
  }
  return out;
}

PlannerResult train_planner(const PlannerSamples& train, const PlannerSamples& validation,
                            const PlannerOptions& options, const EpochCallback& on_epoch) {
  const int64_t embedding = train.codes.cols();
  check_input(train.codes, embedding, "planner training", "training codes");
  check_input(validation.codes, embedding, "planner training", "validation codes");
  check_samples(train, "training");
  check_samples(validation, "validation");
  const Activation activation = parse_activation(options.activation);
  const int64_t actions = action_count();

  std::vector<int64_t> sizes = {embedding + actions};
  sizes.insert(sizes.end(), options.hidden.begin(), options.hidden.end());
  sizes.push_back(actions);

  at::Generator generator = make_generator(options.seed);
  torch::nn::Sequential all;
  Mlp next_head(sizes, activation, Activation::Identity);
  next_head->initialise(generator);
  all->push_back(next_head);
  Mlp current_head(std::vector<int64_t>{embedding, actions}, Activation::Identity, Activation::Identity);
  if (options.predict_current) {
    current_head->initialise(generator);
    all->push_back(current_head);
  }

  const Normalisation normalisation = Normalisation::fit(train.codes);
  const Normalisation current_normalisation = fit_current_normalisation(train.current);
  const auto inputs = [&](const PlannerSamples& s) {
    return torch::cat({to_tensor(normalisation.apply(s.codes)),
                       to_tensor(current_normalisation.apply(to_eigen(one_hot(s.current, actions))))},
                      1);
  };
  const torch::Tensor x_train = inputs(train), x_validation = inputs(validation);
  const torch::Tensor next_train = labels_tensor(train.next), next_validation = labels_tensor(validation.next);
  const torch::Tensor current_train = labels_tensor(train.current);
  const torch::Tensor current_validation = labels_tensor(validation.current);

  const auto loss_of = [&](const torch::Tensor& x, const torch::Tensor& next, const torch::Tensor& current) {
    torch::Tensor loss = torch::cross_entropy_loss(next_head->forward(x), next);
    if (options.predict_current)
      loss = loss + options.current_weight *
                        torch::cross_entropy_loss(current_head->forward(x.slice(1, 0, embedding)), current);
    return loss;
  };
  const BatchLoss batch_loss = [&](const torch::Tensor& batch) {
    return loss_of(x_train.index_select(0, batch), next_train.index_select(0, batch),
                   current_train.index_select(0, batch));
  };
  const ValidationLoss validation_loss = [&] {
    torch::NoGradGuard no_grad;
    return loss_of(x_validation, next_validation, current_validation).item<double>();
  };
  PlannerResult result;
  result.curve = fit(*all, x_train.size(0), batch_loss, validation_loss, options.training, generator, on_epoch);

  result.network = export_planner(next_head, options.predict_current ? current_head : Mlp(nullptr), normalisation,
                                  current_normalisation, options, result.curve);
  return result;
}

JointPlannerResult train_planner_jointly(const TorchScriptNetwork& autoencoder, const JointSamples& train,
                                         const JointSamples& validation, const PlannerOptions& options,
                                         double reconstruction_weight, double input_noise, const EpochCallback& on_epoch) {
  AutoencoderParts ae = autoencoder_parts(autoencoder, "joint planner training: autoencoder");
  const int64_t width = ae.encoder->sizes().front(), embedding = ae.encoder->sizes().back();
  check_input(train.features, width, "joint planner training", "training features");
  check_input(validation.features, width, "joint planner training", "validation features");
  const int64_t actions = action_count();
  const Activation activation = parse_activation(options.activation);

  std::vector<int64_t> sizes = {embedding + actions};
  sizes.insert(sizes.end(), options.hidden.begin(), options.hidden.end());
  sizes.push_back(actions);
  at::Generator generator = make_generator(options.seed);
  Mlp next_head(sizes, activation, Activation::Identity);
  next_head->initialise(generator);
  Mlp current_head(std::vector<int64_t>{embedding, actions}, Activation::Identity, Activation::Identity);
  current_head->initialise(generator);
  torch::nn::Sequential all;
  all->push_back(ae.encoder);
  all->push_back(ae.decoder);
  all->push_back(next_head);
  if (options.predict_current) all->push_back(current_head);

  const torch::Tensor x_train = to_tensor(ae.normalisation.apply(train.features));
  const torch::Tensor x_validation = to_tensor(ae.normalisation.apply(validation.features));
  // The planner's code normalisation is fixed from the starting embedding; it stays an affine
  // part of the planner while the encoder moves.
  Normalisation code_normalisation;
  {
    torch::NoGradGuard no_grad;
    code_normalisation = Normalisation::fit(to_eigen(ae.encoder->forward(x_train)));
  }
  const torch::Tensor code_mean = to_tensor(code_normalisation.mean), code_std = to_tensor(code_normalisation.std);
  const Normalisation current_normalisation = fit_current_normalisation(train.current);
  const auto current_inputs = [&](const std::vector<int>& current) {
    return to_tensor(current_normalisation.apply(to_eigen(one_hot(current, actions))));
  };
  const torch::Tensor onehot_train = current_inputs(train.current), onehot_validation = current_inputs(validation.current);
  const torch::Tensor next_train = labels_tensor(train.next), next_validation = labels_tensor(validation.next);
  const torch::Tensor current_train = labels_tensor(train.current), current_validation = labels_tensor(validation.current);

  const auto loss_of = [&](const torch::Tensor& clean, const torch::Tensor& noisy, const torch::Tensor& onehot,
                           const torch::Tensor& next, const torch::Tensor& current) {
    const torch::Tensor code = ae.encoder->forward(noisy);
    const torch::Tensor z = (code - code_mean) / code_std;
    torch::Tensor loss = torch::cross_entropy_loss(next_head->forward(torch::cat({z, onehot}, 1)), next) +
                         reconstruction_weight * torch::mse_loss(ae.decoder->forward(code), clean);
    if (options.predict_current)
      loss = loss + options.current_weight * torch::cross_entropy_loss(current_head->forward(z), current);
    return loss;
  };
  const BatchLoss batch_loss = [&](const torch::Tensor& batch) {
    const torch::Tensor clean = x_train.index_select(0, batch);
    const torch::Tensor noisy =
        input_noise > 0 ? clean + input_noise * torch::randn(clean.sizes(), generator, torch::kFloat32) : clean;
    return loss_of(clean, noisy, onehot_train.index_select(0, batch), next_train.index_select(0, batch),
                   current_train.index_select(0, batch));
  };
  const ValidationLoss validation_loss = [&] {
    torch::NoGradGuard no_grad;
    return loss_of(x_validation, x_validation, onehot_validation, next_validation, current_validation).item<double>();
  };
  JointPlannerResult result;
  result.planner.curve = fit(*all, x_train.size(0), batch_loss, validation_loss, options.training, generator, on_epoch);
  result.planner.network = export_planner(next_head, options.predict_current ? current_head : Mlp(nullptr),
                                          code_normalisation, current_normalisation, options, result.planner.curve);
  result.planner.network.description["training"]["joint_with_autoencoder"] = true;
  result.planner.network.description["training"]["reconstruction_weight"] = reconstruction_weight;
  ae.description["training"]["fine_tuned_with_planner"] = {{"reconstruction_weight", reconstruction_weight},
                                                           {"input_noise", input_noise},
                                                           {"epochs", result.planner.curve.train.size()},
                                                           {"best_epoch", result.planner.curve.best_epoch + 1}};
  result.autoencoder = export_autoencoder(ae);
  return result;
}

Planner::Planner(const TorchScriptNetwork& network, const std::string& what)
    : module_(load_module(network, kPlannerArchitecture, {"forward", "probabilities"}, what)),
      embedding_(description_size(network, "embedding", what)),
      what_(what) {
  const auto& d = network.description;
  if (!d.contains("actions") || !d["actions"].is_array())
    throw Error(fmt::format("{}: the network description lists no \"actions\"", what));
  actions_ = d["actions"].get<std::vector<std::string>>();
  if (actions_ != action_vocabulary())
    throw Error(fmt::format("{}: the network's action vocabulary differs from the 13-entry data vocabulary", what));
  predicts_current_ = d.value("predict_current", false);
  if (predicts_current_ && !module_.find_method("current_action"))
    throw Error(fmt::format("{}: the description promises a current-action head the archive lacks", what));
}

Eigen::MatrixXd Planner::probabilities(const Eigen::MatrixXd& codes, const std::vector<int>& current) const {
  check_input(codes, embedding_, what_, "codes");
  if (current.size() != static_cast<size_t>(codes.rows()))
    throw Error(fmt::format("{}: {} codes but {} current actions", what_, codes.rows(), current.size()));
  for (int a : current)
    if (a < 0 || a >= static_cast<int>(actions_.size()))
      throw Error(fmt::format("{}: current action index {} outside 0..{}", what_, a, actions_.size() - 1));
  torch::InferenceMode guard;
  const auto p = module_.run_method("probabilities", to_tensor(codes), one_hot(current, action_count()));
  return to_eigen(p.toTensor());
}

std::vector<int> Planner::predict(const Eigen::MatrixXd& codes, const std::vector<int>& current) const {
  return argmax_rows(probabilities(codes, current));
}

Eigen::MatrixXd Planner::current_probabilities(const Eigen::MatrixXd& codes) const {
  if (!predicts_current_) throw Error(fmt::format("{}: this planner has no current-action head", what_));
  check_input(codes, embedding_, what_, "codes");
  torch::InferenceMode guard;
  return to_eigen(module_.run_method("current_action", to_tensor(codes)).toTensor());
}

}  // namespace pipeline::nn
