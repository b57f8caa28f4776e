#include "torchscript.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <sstream>

namespace pipeline::nn {

std::string save_module(const torch::jit::Module& module) {
  std::ostringstream out;
  module.save(out);
  return out.str();
}

torch::jit::Module load_module(const TorchScriptNetwork& network, const std::string& architecture,
                               const std::vector<std::string>& methods, const std::string& what) {
  const auto& d = network.description;
  const std::string found = d.is_object() && d.contains("architecture") && d["architecture"].is_string()
                                ? d["architecture"].get<std::string>()
                                : std::string("(none)");
  if (found != architecture)
    throw Error(fmt::format("{}: the network's architecture is '{}', expected '{}'", what, found, architecture));
  torch::jit::Module module;
  try {
    std::istringstream in(network.torchscript);
    module = torch::jit::load(in);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{}: not a readable TorchScript archive: {}", what, e.what_without_backtrace()));
  }
  for (const auto& m : methods)
    if (!module.find_method(m))
      throw Error(fmt::format("{}: the TorchScript module has no method '{}' required by '{}'", what, m, architecture));
  module.eval();
  return module;
}

int64_t description_size(const TorchScriptNetwork& network, const std::string& key, const std::string& what) {
  const auto& d = network.description;
  if (!d.contains(key) || !d[key].is_number_integer() || d[key].get<int64_t>() <= 0)
    throw Error(fmt::format("{}: the network description has no positive integer '{}'", what, key));
  return d[key].get<int64_t>();
}

}  // namespace pipeline::nn
