// Vicon Nexus CSV exports: the section scanner and the rigid-body reader.
#include "fuzz_input.h"

#include <vicon_csv.h>
#include <vicon_sections.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = pipeline::fuzz::write_input(data, size, "trial.vicon.csv");
  try {
    pipeline::mocap::read_vicon_sections(file);
  } catch (const pipeline::Error&) {
  }
  try {
    pipeline::mocap::read_vicon_csv(file);
  } catch (const pipeline::Error&) {
  }
  return 0;
}
