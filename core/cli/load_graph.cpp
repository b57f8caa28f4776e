#include "load_graph.h"

#include "engine/seed_sweep.h"

#include <cstdio>

namespace pipeline {
inline namespace v0 {

std::optional<Graph> load_graph(Session& session, const std::string& file, const std::vector<std::string>& overrides,
                                GraphPurpose purpose, const std::vector<uint64_t>& seeds) {
  Diagnostics diagnostics;
  PipelineDecl decl = load_pipeline(file, diagnostics);
  apply_overrides(decl, overrides, diagnostics);
  HostRegistry& registry = session.registry();
  // Build even after file errors, so that one pass reports every problem.
  try {
    Graph graph = seeds.empty() ? build_graph(decl, registry, purpose) : build_sweep(decl, registry, purpose, seeds);
    if (diagnostics.empty()) return graph;
  } catch (const ConfigError& e) {
    diagnostics.append(e.diagnostics());
  }
  std::fputs(diagnostics.str().c_str(), stderr);
  if (!session.plugins().errors.empty())
    std::fprintf(stderr, "note: %zu plugin(s) were refused at load time (see above); their stages are unknown\n",
                 session.plugins().errors.size());
  std::fprintf(stderr, "%s: %zu error(s)\n", file.c_str(), diagnostics.size());
  return std::nullopt;
}

}  // namespace v0
}  // namespace pipeline
