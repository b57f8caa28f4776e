// Built twice under two file names: the same plugin found in two places.
#include <pipe/sdk.h>

struct Nothing : pipeline::Stage {
  Nothing() : Stage("dup.nothing", "Makes an empty text.") {}
  pipeline::Output<pipeline::Text> text = output<pipeline::Text>("text", "Empty.");
  void run(pipeline::Context& ctx) const override { ctx.set(text, pipeline::Text("")); }
};

PIPE_PLUGIN("dup", "1.0", [](pipeline::Registry& r) { r.stage<Nothing>(); })
