// Reading a graph file with overrides into a validated graph, printing every error.
#pragma once

#include "engine/graph.h"
#include "session.h"

#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// Prints all configuration errors to stderr and returns nothing when there are any. A graph
// built to be checked loads no plugin (GraphPurpose). With `seeds`, the graph is a seed sweep:
// the file built once per seed in place of its `seed:`, as one graph (seed_sweep.h).
std::optional<Graph> load_graph(Session& session, const std::string& file, const std::vector<std::string>& overrides,
                                GraphPurpose purpose, const std::vector<uint64_t>& seeds = {});

}  // namespace v0
}  // namespace pipeline
