// Plugin entry point. A plugin is a shared object exporting one C symbol, pipe_plugin_entry,
// that returns a descriptor. The host checks the ABI version, the descriptor's own size and
// alignment, and the SDK build id before calling anything else in it, because two shared
// objects built with different compilers, standard libraries or Eigen alignment settings
// corrupt each other's memory. Write one line per plugin:
//
//   PIPE_PLUGIN("example", "1.0.0", [](pipeline::Registry& r) { r.stage<Scale>(); })
#pragma once

#include <pipe/registry.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <spdlog/version.h>

#include <cstdint>

// Bumped whenever the descriptor, Registry, Context, Stage or a core value type changes layout.
#define PIPE_ABI_VERSION 3
#define PIPE_SDK_VERSION "0.1.0"

#define PIPE_STRINGIFY_(x) #x
#define PIPE_STRINGIFY(x) PIPE_STRINGIFY_(x)

// Everything that must match between the host and a plugin for shared C++ objects to be safe.
#define PIPE_SDK_BUILD_ID                                                                        \
  "pipe-sdk " PIPE_SDK_VERSION "; gcc " __VERSION__ "; libstdc++ " PIPE_STRINGIFY(__GLIBCXX__)  \
  " cxx11-abi " PIPE_STRINGIFY(_GLIBCXX_USE_CXX11_ABI) "; eigen " PIPE_STRINGIFY(               \
      EIGEN_WORLD_VERSION) "." PIPE_STRINGIFY(EIGEN_MAJOR_VERSION) "." PIPE_STRINGIFY(          \
      EIGEN_MINOR_VERSION) " max-align " PIPE_STRINGIFY(EIGEN_MAX_ALIGN_BYTES) " static-align " \
      PIPE_STRINGIFY(EIGEN_MAX_STATIC_ALIGN_BYTES) "; json " PIPE_STRINGIFY(                    \
          NLOHMANN_JSON_VERSION_MAJOR) "." PIPE_STRINGIFY(NLOHMANN_JSON_VERSION_MINOR) "; spdlog " \
      PIPE_STRINGIFY(SPDLOG_VER_MAJOR) "." PIPE_STRINGIFY(SPDLOG_VER_MINOR)

extern "C" {
struct pipe_plugin_descriptor {
  uint32_t abi_version;
  uint32_t descriptor_size;
  uint32_t descriptor_align;
  const char* name;
  const char* version;
  const char* sdk_build_id;
  void (*register_all)(pipeline::Registry& registry);
};
}

#define PIPE_PLUGIN_ENTRY_SYMBOL "pipe_plugin_entry"

#define PIPE_PLUGIN(NAME, VERSION, REGISTER)                                                  \
  extern "C" __attribute__((visibility("default"))) const pipe_plugin_descriptor*            \
  pipe_plugin_entry() {                                                                       \
    static const pipe_plugin_descriptor descriptor{                                           \
        PIPE_ABI_VERSION, sizeof(pipe_plugin_descriptor), alignof(pipe_plugin_descriptor),    \
        NAME,             VERSION,                        PIPE_SDK_BUILD_ID,                  \
        [](pipeline::Registry& registry) { (REGISTER)(registry); }};                             \
    return &descriptor;                                                                       \
  }
