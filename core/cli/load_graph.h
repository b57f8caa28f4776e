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
// built to be checked loads no plugin (GraphPurpose).
std::optional<Graph> load_graph(Session& session, const std::string& file, const std::vector<std::string>& overrides,
                                GraphPurpose purpose);

}  // namespace v0
}  // namespace pipeline
