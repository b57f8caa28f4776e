// PCFG grammar files (the thesis' probabilistic context-free grammar text format).
#include <pipe_grammar/pcfg_format.h>

#include <pipe/error.h>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::grammar::parse_pcfg(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pcfg");
  } catch (const pipeline::Error&) {
  }
  return 0;
}
