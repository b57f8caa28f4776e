#include <pipe/vocab/models.h>

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

TactileAutoencoder::~TactileAutoencoder() = default;
NextActionPlanner::~NextActionPlanner() = default;
EmbodimentMapping::~EmbodimentMapping() = default;

namespace vocab {

namespace {
constexpr const char* kArchive = "network.pt";
constexpr const char* kDescription = "network.json";
}  // namespace

void write_network(const TorchScriptNetwork& network, const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  io::write_file_atomic(directory / kArchive, network.torchscript);
  io::write_json(directory / kDescription, network.description);
}

TorchScriptNetwork read_network(const std::filesystem::path& directory) {
  for (const char* name : {kArchive, kDescription})
    if (!std::filesystem::is_regular_file(directory / name))
      throw Error(fmt::format("network directory '{}' has no {}", directory.string(), name));
  TorchScriptNetwork network;
  network.torchscript = io::read_file(directory / kArchive);
  network.description = io::read_json(directory / kDescription);
  if (!network.description.is_object() || !network.description.contains("architecture"))
    throw Error(fmt::format("'{}' does not name an \"architecture\"", (directory / kDescription).string()));
  return network;
}

}  // namespace vocab

namespace {

template <class T>
Codec network_codec() {
  return Codec{1, 1, "",
               [](const Value& value, const std::filesystem::path& path) {
                 vocab::write_network(static_cast<const T&>(value).network, path);
               },
               [](const std::filesystem::path& path, int) -> ValuePtr {
                 auto value = std::make_shared<T>();
                 value->network = vocab::read_network(path);
                 return value;
               }};
}

void register_model_types(Registry& r) {
  r.value_type<TactileAutoencoder>(
      "Autoencoder of the glove's pose+force feature (TorchScript network.pt + network.json).",
      network_codec<TactileAutoencoder>());
  r.value_type<NextActionPlanner>(
      "Bottom-up planner p(next action | embedding, current action) (TorchScript network.pt + network.json).",
      network_codec<NextActionPlanner>());
  r.value_type<EmbodimentMapping>(
      "Embodiment mapping from the robot's wrench and gripper to the human embedding (TorchScript + JSON).",
      network_codec<EmbodimentMapping>());
}

}  // namespace

PIPE_VOCAB_TYPES(register_model_types)

}  // namespace v0
}  // namespace pipe
