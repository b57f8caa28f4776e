// A stage's contract (StageSpec) as JSON and back, for the registry cache: validating a graph
// against the specs kept there needs no plugin loaded.
#pragma once

#include <pipe/spec.h>

#include <nlohmann/json.hpp>

#include <optional>

namespace pipeline {
inline namespace v0 {

// Every field of the spec; nothing when JSON cannot hold it exactly (a NaN or infinite bound or
// default, which JSON writes as null), so that a cache never holds a spec that differs from the
// plugin's.
std::optional<nlohmann::json> spec_to_json(const StageSpec& spec);

// Throws (nlohmann's type errors, std::runtime_error) for a missing, mistyped or unknown field.
StageSpec spec_from_json(const nlohmann::json& j);

}  // namespace v0
}  // namespace pipeline
