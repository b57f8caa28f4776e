// Trained networks of the neural compatibility model (feeling-the-force paper, section IV-C,
// Fig. 7): the tactile autoencoder, the bottom-up next-action planner and the embodiment
// mapping. Each is a TorchScript archive plus a JSON description, so that the vocabulary needs
// no tensor library: the plugin that trained a network loads the archive, and a user can open
// the same file in Python with torch.jit.load. Normalisation statistics live inside the archive
// (buffers input_mean, input_std applied by its methods) and are copied into the description.
//
// On disk a network is a directory: network.pt (the TorchScript archive) and network.json (the
// description: "architecture", layer sizes, the action vocabulary where relevant, the
// normalisation copy and a training summary).
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace pipeline {
inline namespace v0 {

struct PIPE_VOCAB_API TorchScriptNetwork {
  std::string torchscript;     // the bytes of a TorchScript archive (a zip file)
  nlohmann::json description;  // "architecture" names what the archive's methods compute
};

// 159-d glove pose+force feature <-> low-dimensional fluent embedding. Methods of the archive:
// encode(x: N x input) -> N x embedding, decode(z) -> N x input, forward(x) = decode(encode(x)),
// all in the feature's own units.
struct PIPE_VOCAB_API TactileAutoencoder : Value {
  PIPE_VALUE_TYPE("TactileAutoencoder");
  ~TactileAutoencoder() override;
  TorchScriptNetwork network;
};

// p(a_{k+1} | a_k, f_k): forward(code: N x embedding, current: N x actions one-hot) -> N x actions
// logits of the next action; the description lists the action vocabulary in index order.
struct PIPE_VOCAB_API NextActionPlanner : Value {
  PIPE_VALUE_TYPE("NextActionPlanner");
  ~NextActionPlanner() override;
  TorchScriptNetwork network;
};

// Robot state (Fx, Fy, Fz, Tx, Ty, Tz, gripper) -> human embedding: forward(x: N x 7) -> N x embedding.
// Units as in robot/*.csv: N, N m, and the gripper's raw position register (0..255; 12 open, about
// 98-137 closed on a cap), not the original code's reading / 255.
struct PIPE_VOCAB_API EmbodimentMapping : Value {
  PIPE_VALUE_TYPE("EmbodimentMapping");
  ~EmbodimentMapping() override;
  TorchScriptNetwork network;
};

namespace vocab {
// The codec's directory layout, shared with plugins that read or write networks themselves.
PIPE_VOCAB_API void write_network(const TorchScriptNetwork& network, const std::filesystem::path& directory);
// Throws pipeline::Error naming the directory and the missing or unreadable file.
PIPE_VOCAB_API TorchScriptNetwork read_network(const std::filesystem::path& directory);
}  // namespace vocab

}  // namespace v0
}  // namespace pipe
