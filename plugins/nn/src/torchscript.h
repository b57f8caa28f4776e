// Moving networks between TorchScript archives (bytes) and live modules, with the checks that
// keep a network of one architecture from being used as another.
#pragma once

#include <pipe/vocab/models.h>

#include <torch/script.h>

#include <string>
#include <vector>

namespace pipeline::nn {

std::string save_module(const torch::jit::Module& module);

// Loads the archive after checking that description["architecture"] is `architecture` and that
// the module has every method in `methods`; errors name `what` (e.g. the input port).
torch::jit::Module load_module(const TorchScriptNetwork& network, const std::string& architecture,
                               const std::vector<std::string>& methods, const std::string& what);

// description[key] as a positive integer; throws naming `what` and the key.
int64_t description_size(const TorchScriptNetwork& network, const std::string& key, const std::string& what);

}  // namespace pipeline::nn
