// How the shared vocabulary registers its value types. Each topic file of the vocabulary adds
// its types with PIPE_VOCAB_TYPES; the host calls register_all() once at start-up, so every
// plugin sees the same types whichever plugin produces them.
#pragma once

#include <pipe/registry.h>

#define PIPE_VOCAB_API __attribute__((visibility("default")))

namespace pipeline {
inline namespace v0 {
namespace vocab {

using TypeRegistration = void (*)(Registry& registry);

struct PIPE_VOCAB_API AutoRegister {
  explicit AutoRegister(TypeRegistration registration);
};

PIPE_VOCAB_API void register_all(Registry& registry);

}  // namespace vocab
}  // namespace v0
}  // namespace pipeline

// In a vocabulary .cpp file: PIPE_VOCAB_TYPES(register_mesh_types)
#define PIPE_VOCAB_TYPES(FN) static ::pipeline::vocab::AutoRegister pipe_vocab_registration_##FN(FN);
