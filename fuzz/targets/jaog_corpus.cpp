// jAOG corpus files (sentences of terminal ids) and their symbol mappings.
#include "fuzz_input.h"

#include <pipe_grammar/jaog_format.h>

#include <pipe/error.h>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::grammar::parse_jaog_corpus(std::string(reinterpret_cast<const char*>(data), size), "fuzz.txt");
  } catch (const pipeline::Error&) {
  }
  try {
    pipeline::grammar::read_symbol_mapping(pipeline::fuzz::write_input(data, size, "mapping.txt"));
  } catch (const pipeline::Error&) {
  }
  return 0;
}
