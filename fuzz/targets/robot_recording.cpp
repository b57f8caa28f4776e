// Baxter's recorded trials (CSV of joint and sensor samples), as the baxter plugin reads them.
#include "fuzz_input.h"

#include <recordings.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::baxter::read_recording(pipeline::fuzz::write_input(data, size, "trial.csv"));
  } catch (const pipeline::Error&) {
  }
  return 0;
}
