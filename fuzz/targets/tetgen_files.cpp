// TetGen meshes: m.node, m.ele and the optional m.face, as a bundle.
#include "fuzz_input.h"

#include <tetgen_files.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::fem::read_tetgen(pipeline::fuzz::write_bundle(data, size, "m.node") / "m");
  } catch (const pipeline::Error&) {
  }
  return 0;
}
