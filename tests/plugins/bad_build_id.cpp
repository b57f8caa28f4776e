// A plugin built with another compiler / Eigen configuration.
#include <pipe/plugin.h>

extern "C" __attribute__((visibility("default"))) const pipe_plugin_descriptor* pipe_plugin_entry() {
  static const pipe_plugin_descriptor d{PIPE_ABI_VERSION, sizeof(pipe_plugin_descriptor), alignof(pipe_plugin_descriptor),
                                        "badbuild", "1.0", "pipe-sdk 0.1.0; gcc 4.8; eigen 3.2.0 max-align 32",
                                        [](pipeline::Registry&) {}};
  return &d;
}
