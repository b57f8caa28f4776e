// The codec of an interface value type (a planning term): a value is a directory holding what
// its implementation's codec writes, plus manifest.json naming that implementation and its
// format version, e.g. {"type": "BottomUpTerm", "implementation": "nn.compatibility_term",
// "version": 1, "plugin": "nn", "plugin_version": "0.1.0"}. Reading looks the implementation up
// among those the loaded plugins registered.
#pragma once

#include <pipe/value.h>

#include <string>

namespace pipeline {
inline namespace v0 {

class HostRegistry;

// The manifest's file name inside the value's directory; implementations must not write it.
inline constexpr const char* kImplementationManifest = "manifest.json";

// `registry` must outlive the codec (it is the registry the interface is registered in).
Codec implementation_codec(const HostRegistry& registry, std::string interface_type);

}  // namespace v0
}  // namespace pipeline
