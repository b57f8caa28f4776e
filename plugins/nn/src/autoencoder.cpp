#include "autoencoder.h"

#include "mlp.h"
#include "normalisation.h"
#include "torchscript.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::nn {

void check_input(const Eigen::MatrixXd& m, int64_t cols, const std::string& what, const char* name) {
  if (m.cols() != cols)
    throw Error(fmt::format("{}: {} has {} features a row, the network expects {}", what, name, m.cols(), cols));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(r, c)))
        throw Error(fmt::format("{}: {} row {} feature {} is not finite ({})", what, name, r, c, m(r, c)));
}

AutoencoderResult train_autoencoder(const Eigen::MatrixXd& train, const Eigen::MatrixXd& validation,
                                    const AutoencoderOptions& options, const EpochCallback& on_epoch) {
  const int64_t width = train.cols();
  check_input(train, width, "autoencoder training", "training features");
  check_input(validation, width, "autoencoder training", "validation features");
  if (options.embedding <= 0) throw Error("the embedding size must be positive");
  const Activation activation = parse_activation(options.activation);

  std::vector<int64_t> encoder_sizes = {width};
  encoder_sizes.insert(encoder_sizes.end(), options.hidden.begin(), options.hidden.end());
  encoder_sizes.push_back(options.embedding);
  const std::vector<int64_t> decoder_sizes(encoder_sizes.rbegin(), encoder_sizes.rend());

  at::Generator generator = make_generator(options.seed);
  torch::nn::Sequential both;  // one parameter list for the optimiser and for early stopping
  Mlp encoder(encoder_sizes, activation, activation);
  Mlp decoder(decoder_sizes, activation, Activation::Identity);
  encoder->initialise(generator);
  decoder->initialise(generator);
  both->push_back(encoder);
  both->push_back(decoder);

  const Normalisation normalisation = Normalisation::fit(train);
  const torch::Tensor x_train = to_tensor(normalisation.apply(train));
  const torch::Tensor x_validation = to_tensor(normalisation.apply(validation));

  const BatchLoss batch_loss = [&](const torch::Tensor& batch) {
    const torch::Tensor clean = x_train.index_select(0, batch);
    torch::Tensor noisy = clean;
    if (options.input_noise > 0)
      noisy = clean + options.input_noise * torch::randn(clean.sizes(), generator, torch::kFloat32);
    const torch::Tensor code = encoder->forward(noisy, options.dropout, &generator);
    return torch::mse_loss(decoder->forward(code, options.dropout, &generator), clean);
  };
  const ValidationLoss validation_loss = [&] {
    torch::NoGradGuard no_grad;
    return torch::mse_loss(decoder->forward(encoder->forward(x_validation)), x_validation).item<double>();
  };
  AutoencoderResult result;
  result.curve = fit(*both, x_train.size(0), batch_loss, validation_loss, options.training, generator, on_epoch);

  AutoencoderParts parts{encoder, decoder, normalisation,
                         {{"hidden", options.hidden},
                          {"activation", options.activation},
                          {"training",
                           {{"seed", options.seed},
                            {"epochs", result.curve.train.size()},
                            {"best_epoch", result.curve.best_epoch + 1},
                            {"best_validation_loss", result.curve.best_validation()},
                            {"input_noise", options.input_noise},
                            {"dropout", options.dropout}}}}};
  result.network = export_autoencoder(parts);
  return result;
}

TorchScriptNetwork export_autoencoder(const AutoencoderParts& parts) {
  torch::jit::Module module("__torch__.pipe.TactileAutoencoder");
  parts.normalisation.register_buffers(module, "input");
  const std::string encode_body = script_mlp(module, parts.encoder, "encoder", "x");
  const std::string decode_body = script_mlp(module, parts.decoder, "decoder", "z");
  module.define(fmt::format(R"(
def encode(self, x):
    x = (x - self.input_mean) / self.input_std
{}    return x

def decode(self, z):
{}    return z * self.input_std + self.input_mean

def forward(self, x):
    return self.decode(self.encode(x))
)",
                            encode_body, decode_body));
  TorchScriptNetwork network;
  network.torchscript = save_module(module);
  network.description = parts.description;
  network.description["architecture"] = kAutoencoderArchitecture;
  network.description["input"] = parts.encoder->sizes().front();
  network.description["embedding"] = parts.encoder->sizes().back();
  network.description["normalisation"] = parts.normalisation.to_json();
  return network;
}

AutoencoderParts autoencoder_parts(const TorchScriptNetwork& network, const std::string& what) {
  auto module = load_module(network, kAutoencoderArchitecture, {"encode", "decode"}, what);
  const auto& d = network.description;
  if (!d.contains("hidden") || !d.contains("activation"))
    throw Error(fmt::format("{}: the description lacks \"hidden\" or \"activation\"", what));
  std::vector<int64_t> sizes = {description_size(network, "input", what)};
  for (int64_t h : d["hidden"].get<std::vector<int64_t>>()) sizes.push_back(h);
  sizes.push_back(description_size(network, "embedding", what));
  const Activation activation = parse_activation(d["activation"].get<std::string>());
  AutoencoderParts parts{Mlp(sizes, activation, activation),
                         Mlp(std::vector<int64_t>(sizes.rbegin(), sizes.rend()), activation, Activation::Identity), {}, d};
  parts.description.erase("architecture");
  load_mlp(module, parts.encoder, "encoder", what);
  load_mlp(module, parts.decoder, "decoder", what);
  parts.normalisation.mean = to_eigen(module.attr("input_mean").toTensor().unsqueeze(0));
  parts.normalisation.std = to_eigen(module.attr("input_std").toTensor().unsqueeze(0));
  return parts;
}

Autoencoder::Autoencoder(const TorchScriptNetwork& network, const std::string& what)
    : module_(load_module(network, kAutoencoderArchitecture, {"encode", "decode", "forward"}, what)),
      input_(description_size(network, "input", what)),
      embedding_(description_size(network, "embedding", what)),
      what_(what) {
  const auto mean = module_.attr("input_mean").toTensor();
  if (mean.numel() != input_)
    throw Error(fmt::format("{}: the archive normalises {} features but the description says {}", what, mean.numel(),
                            input_));
}

void Autoencoder::check(const Eigen::MatrixXd& features) const { check_input(features, input_, what_, "features"); }

Eigen::MatrixXd Autoencoder::encode(const Eigen::MatrixXd& features) const {
  check(features);
  torch::InferenceMode guard;
  return to_eigen(module_.run_method("encode", to_tensor(features)).toTensor());
}

Eigen::MatrixXd Autoencoder::reconstruct(const Eigen::MatrixXd& features) const {
  check(features);
  torch::InferenceMode guard;
  return to_eigen(module_.forward({to_tensor(features)}).toTensor());
}

double Autoencoder::standardised_error(const Eigen::MatrixXd& features) const {
  const Eigen::RowVectorXd std = to_eigen(module_.attr("input_std").toTensor().unsqueeze(0));
  const Eigen::MatrixXd residual = (features - reconstruct(features)).array().rowwise() / std.array();
  return residual.array().square().mean();
}

double Autoencoder::raw_error(const Eigen::MatrixXd& features) const {
  return (features - reconstruct(features)).array().square().mean();
}

}  // namespace pipeline::nn
