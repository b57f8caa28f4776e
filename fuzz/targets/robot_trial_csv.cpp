// Baxter's recorded trials as the nn plugin reads them into training samples.
#include "fuzz_input.h"

#include <robot_csv.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::nn::read_robot_trial(pipeline::fuzz::write_input(data, size, "trial.csv"));
  } catch (const pipeline::Error&) {
  }
  return 0;
}
