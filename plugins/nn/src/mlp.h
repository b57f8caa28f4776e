// A stack of affine layers with one non-linearity after each hidden layer, the building block of
// all three networks, and its TorchScript rendering.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace pipeline::nn {

enum class Activation { Sigmoid, Relu, Tanh, Identity };
Activation parse_activation(const std::string& name);  // "sigmoid", "relu", "tanh", "identity"
const char* activation_name(Activation a);
torch::Tensor activate(Activation a, const torch::Tensor& x);

class MlpImpl : public torch::nn::Module {
 public:
  // sizes = {in, hidden..., out}; `hidden` after every layer but the last, `last` after it.
  MlpImpl(std::vector<int64_t> sizes, Activation hidden, Activation last);

  // Dropout with this drop probability after each hidden non-linearity while training
  // (inverted dropout, masks drawn from `generator`); no dropout when generator is null.
  torch::Tensor forward(torch::Tensor x, double dropout = 0.0, at::Generator* generator = nullptr);

  // Glorot-uniform weights (suits sigmoid and tanh; ReLU layers use He-uniform), zero biases,
  // drawn from `generator` so that a seed fixes the initial network.
  void initialise(at::Generator& generator);

  const std::vector<int64_t>& sizes() const { return sizes_; }
  Activation hidden_activation() const { return hidden_; }
  Activation last_activation() const { return last_; }
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }

 private:
  std::vector<int64_t> sizes_;
  Activation hidden_;
  Activation last_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

// Copies the MLP's weights into `module` as parameters <prefix>_<i>_weight / _bias and returns
// TorchScript statements that apply it to variable `var` (indented for a method body).
std::string script_mlp(torch::jit::Module& module, const Mlp& mlp, const std::string& prefix, const std::string& var);

// Copies parameters <prefix>_<i>_weight / _bias of `module` into the MLP; throws pipeline::Error
// naming `what` when one is missing or of another shape.
void load_mlp(const torch::jit::Module& module, Mlp& mlp, const std::string& prefix, const std::string& what);

}  // namespace pipeline::nn
