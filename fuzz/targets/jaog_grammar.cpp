// jAOG grammar files (the thesis' And-Or grammar text format).
#include <pipe_grammar/jaog_format.h>

#include <pipe/error.h>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    pipeline::grammar::parse_jaog_grammar(std::string(reinterpret_cast<const char*>(data), size), "fuzz.jaog");
  } catch (const pipeline::Error&) {
  }
  return 0;
}
