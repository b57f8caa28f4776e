// How a saved bottom-up term is written and read back (pipe exec, the cache): the nn plugin's
// implementation of the BottomUpTerm interface registers its codec under this name.
#pragma once

#include <pipe/registry.h>

namespace pipeline::nn {

inline constexpr const char* kBottomUpTermImplementation = "nn.compatibility_term";

// Format 1: planner/ and mapping/, each a network directory as the NextActionPlanner and
// EmbodimentMapping codecs write it (network.pt, network.json), holding the archives' bytes as
// they were trained, so a read term gives bit-identical distributions.
void register_term_codec(Registry& registry);

}  // namespace pipeline::nn
