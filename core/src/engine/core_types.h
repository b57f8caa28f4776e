// Codecs of the core value types (Matrix, Vector, Table, Text, Json, Path, Distribution).
#pragma once

#include <pipe/registry.h>

namespace pipeline {
inline namespace v0 {

void register_core_types(Registry& registry);

}  // namespace v0
}  // namespace pipeline
