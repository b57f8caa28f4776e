#include "implementation_codec.h"

#include "host_registry.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <cxxabi.h>
#include <fmt/format.h>

#include <cstdlib>
#include <memory>

namespace pipeline {
inline namespace v0 {
namespace {

namespace fs = std::filesystem;

std::string class_name(const Value& value) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(typeid(value).name(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? name.get() : typeid(value).name();
}

std::string joined_or_none(const std::vector<std::string>& names) {
  return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
}

void write(const HostRegistry& registry, const std::string& interface_type, const Value& value, const fs::path& dir) {
  const Implementation* impl = registry.implementation_of(value);
  if (!impl)
    throw Error(fmt::format("this {} (class {}) cannot be written: no loaded plugin registers a codec for that implementation "
                            "(implementations with one: {})",
                            interface_type, class_name(value), joined_or_none(registry.implementation_names(interface_type))));
  impl->info.codec.write(value, dir);
  const fs::path manifest = dir / kImplementationManifest;
  if (fs::exists(manifest))
    throw Error(fmt::format("implementation '{}' wrote {}, the file pipe keeps for its manifest", impl->info.name, manifest.string()));
  io::write_json(manifest, {{"type", interface_type},
                            {"implementation", impl->info.name},
                            {"version", impl->info.codec.version},
                            {"plugin", impl->plugin},
                            {"plugin_version", impl->version}});
}

ValuePtr read(const HostRegistry& registry, const std::string& interface_type, const fs::path& dir) {
  const fs::path file = dir / kImplementationManifest;
  if (!fs::is_regular_file(file))
    throw Error(fmt::format("{}: no {} saying which implementation of {} the directory holds", dir.string(),
                            kImplementationManifest, interface_type));
  const nlohmann::json manifest = io::read_json(file);
  auto field = [&](const char* name, bool (nlohmann::json::*is_kind)() const noexcept, const char* kind) -> const nlohmann::json& {
    if (!manifest.is_object() || !manifest.contains(name) || !(manifest[name].*is_kind)())
      throw Error(fmt::format("{}: field '{}' is missing or not {}", file.string(), name, kind));
    return manifest[name];
  };
  const std::string type = field("type", &nlohmann::json::is_string, "a string").get<std::string>();
  if (type != interface_type)
    throw Error(fmt::format("{}: field 'type' is '{}', expected '{}'", file.string(), type, interface_type));
  const std::string name = field("implementation", &nlohmann::json::is_string, "a string").get<std::string>();
  const int version = field("version", &nlohmann::json::is_number_integer, "an integer").get<int>();
  const Implementation* impl = registry.find_implementation(interface_type, name);
  if (!impl) {
    const std::string writer = manifest.contains("plugin") && manifest["plugin"].is_string()
                                   ? fmt::format(" (written by plugin '{}')", manifest["plugin"].get<std::string>())
                                   : "";
    throw Error(fmt::format("{}: field 'implementation': no loaded plugin provides '{}'{}; loaded implementations of {}: {}",
                            file.string(), name, writer, interface_type,
                            joined_or_none(registry.implementation_names(interface_type))));
  }
  const Codec& codec = impl->info.codec;
  if (version < codec.min_version || version > codec.version)
    throw Error(fmt::format("{}: field 'version': {} format version {}; plugin '{}' {} reads versions {} to {}", file.string(), name,
                            version, impl->plugin, impl->version, codec.min_version, codec.version));
  ValuePtr value = codec.read(dir, version);
  if (!value || value->type_name() != interface_type)
    throw Error(fmt::format("{}: implementation '{}' read back {} instead of a {}", dir.string(), name,
                            value ? value->type_name() : "nothing", interface_type));
  return value;
}

}  // namespace

Codec implementation_codec(const HostRegistry& registry, std::string interface_type) {
  const HostRegistry* r = &registry;
  return Codec{1, 1, "",
               [r, interface_type](const Value& value, const fs::path& dir) { write(*r, interface_type, value, dir); },
               [r, interface_type](const fs::path& dir, int) { return read(*r, interface_type, dir); }};
}

}  // namespace v0
}  // namespace pipeline
