// NumPy .npy files (Matrix and Vector values, and any array a user hands to a stage).
#include "fuzz_input.h"

#include <pipe/error.h>
#include <pipe/io.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::io::read_npy(pipeline::fuzz::write_input(data, size, "array.npy"));
  } catch (const pipeline::Error&) {
  }
  return 0;
}
