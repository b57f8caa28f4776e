// The human demonstration windows, MATLAB 5 .mat files read with matio.
#include "fuzz_input.h"

#include <mat_windows.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::glove::read_window_file(pipeline::fuzz::write_input(data, size, "grasp_windows.mat"));
  } catch (const pipeline::Error&) {
  }
  return 0;
}
