// A plugin built against a different ABI version.
#include <pipe/plugin.h>

extern "C" __attribute__((visibility("default"))) const pipe_plugin_descriptor* pipe_plugin_entry() {
  static const pipe_plugin_descriptor d{999, sizeof(pipe_plugin_descriptor), alignof(pipe_plugin_descriptor),
                                        "badabi", "1.0", PIPE_SDK_BUILD_ID, [](pipeline::Registry&) {}};
  return &d;
}
