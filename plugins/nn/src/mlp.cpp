#include "mlp.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

namespace pipeline::nn {

Activation parse_activation(const std::string& name) {
  if (name == "sigmoid") return Activation::Sigmoid;
  if (name == "relu") return Activation::Relu;
  if (name == "tanh") return Activation::Tanh;
  if (name == "identity") return Activation::Identity;
  throw Error(fmt::format("unknown activation '{}' (expected sigmoid, relu, tanh or identity)", name));
}

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::Sigmoid: return "sigmoid";
    case Activation::Relu: return "relu";
    case Activation::Tanh: return "tanh";
    case Activation::Identity: return "identity";
  }
  return "identity";
}

torch::Tensor activate(Activation a, const torch::Tensor& x) {
  switch (a) {
    case Activation::Sigmoid: return torch::sigmoid(x);
    case Activation::Relu: return torch::relu(x);
    case Activation::Tanh: return torch::tanh(x);
    case Activation::Identity: return x;
  }
  return x;
}

MlpImpl::MlpImpl(std::vector<int64_t> sizes, Activation hidden, Activation last)
    : sizes_(std::move(sizes)), hidden_(hidden), last_(last) {
  if (sizes_.size() < 2) throw Error("a network needs at least an input and an output size");
  for (int64_t s : sizes_)
    if (s <= 0) throw Error(fmt::format("layer size {} must be positive", s));
  for (size_t i = 0; i + 1 < sizes_.size(); ++i)
    layers_.push_back(register_module("layer" + std::to_string(i), torch::nn::Linear(sizes_[i], sizes_[i + 1])));
}

torch::Tensor MlpImpl::forward(torch::Tensor x, double dropout, at::Generator* generator) {
  for (size_t i = 0; i < layers_.size(); ++i) {
    const bool last = i + 1 == layers_.size();
    x = activate(last ? last_ : hidden_, layers_[i]->forward(x));
    if (!last && generator && dropout > 0) {
      auto keep = torch::empty_like(x).bernoulli_(1.0 - dropout, *generator);
      x = x * keep / (1.0 - dropout);
    }
  }
  return x;
}

void MlpImpl::initialise(at::Generator& generator) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < layers_.size(); ++i) {
    const auto fan_in = static_cast<double>(sizes_[i]);
    const auto fan_out = static_cast<double>(sizes_[i + 1]);
    const Activation a = i + 1 == layers_.size() ? last_ : hidden_;
    const double bound = a == Activation::Relu ? std::sqrt(6.0 / fan_in) : std::sqrt(6.0 / (fan_in + fan_out));
    layers_[i]->weight.uniform_(-bound, bound, generator);
    layers_[i]->bias.zero_();
  }
}

std::string script_mlp(torch::jit::Module& module, const Mlp& mlp, const std::string& prefix, const std::string& var) {
  std::string body;
  const auto& layers = mlp->layers();
  for (size_t i = 0; i < layers.size(); ++i) {
    const std::string w = fmt::format("{}_{}_weight", prefix, i);
    const std::string b = fmt::format("{}_{}_bias", prefix, i);
    module.register_parameter(w, layers[i]->weight.detach().clone(), false);
    module.register_parameter(b, layers[i]->bias.detach().clone(), false);
    const Activation a = i + 1 == layers.size() ? mlp->last_activation() : mlp->hidden_activation();
    // addmm(b, x, w^T) is what torch::nn::Linear computes for 2-d inputs, so outputs agree bit for bit.
    std::string affine = fmt::format("torch.addmm(self.{}, {}, self.{}.t())", b, var, w);
    switch (a) {
      case Activation::Sigmoid: affine = "torch.sigmoid(" + affine + ")"; break;
      case Activation::Relu: affine = "torch.relu(" + affine + ")"; break;
      case Activation::Tanh: affine = "torch.tanh(" + affine + ")"; break;
      case Activation::Identity: break;
    }
    body += fmt::format("    {} = {}\n", var, affine);
  }
  return body;
}

void load_mlp(const torch::jit::Module& module, Mlp& mlp, const std::string& prefix, const std::string& what) {
  torch::NoGradGuard no_grad;
  const auto& layers = mlp->layers();
  for (size_t i = 0; i < layers.size(); ++i)
    for (auto [name, target] : {std::pair{fmt::format("{}_{}_weight", prefix, i), layers[i]->weight},
                                std::pair{fmt::format("{}_{}_bias", prefix, i), layers[i]->bias}}) {
      if (!module.hasattr(name)) throw Error(fmt::format("{}: the archive has no parameter '{}'", what, name));
      const auto value = module.attr(name).toTensor();
      if (value.sizes() != target.sizes())
        throw Error(fmt::format("{}: parameter '{}' has shape {}, the description implies {}", what, name,
                                fmt::join(value.sizes(), "x"), fmt::join(target.sizes(), "x")));
      target.copy_(value);
    }
}

}  // namespace pipeline::nn
