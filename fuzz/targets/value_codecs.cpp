// Every value codec the core and the shared vocabulary register, read back as `pipe exec` and
// the cache read them (read_value: payload and optional sidecar). The input's first line names
// the value type; the rest is a bundle of the files around the payload `value.<extension>`
// (`value/...` for a directory codec, `value[.ext].meta.json` for a sidecar); without a header
// the rest is the payload file itself.
#include "fuzz_input.h"

#include <host_registry.h>
#include <value_files.h>

#include <pipe/error.h>

#include <string_view>

namespace {

const pipeline::HostRegistry& registry() {
  static const auto* r = new pipeline::HostRegistry();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t line_end = input.find('\n');
  if (line_end == std::string_view::npos) return 0;
  const std::string type_name(input.substr(0, line_end));
  const pipeline::ValueType* type = registry().value_type(type_name);
  if (!type || !type->info.codec || type->implemented) return 0;
  const std::string& extension = type->info.codec->extension;
  const std::string payload = extension.empty() ? "value" : "value." + extension;
  const auto dir = pipeline::fuzz::write_bundle(data + line_end + 1, size - line_end - 1, payload);
  try {
    pipeline::read_value(dir / payload, type_name, registry());
  } catch (const pipeline::Error&) {
  }
  return 0;
}
