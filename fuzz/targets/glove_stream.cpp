// Glove streams: <id>.glove.csv with its optional .glove.json and .segments.csv, as a bundle.
#include "fuzz_input.h"

#include <stream_format.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::glove::read_glove_stream(pipeline::fuzz::write_bundle(data, size, "r.glove.csv") / "r.glove.csv");
  } catch (const pipeline::Error&) {
  }
  return 0;
}
