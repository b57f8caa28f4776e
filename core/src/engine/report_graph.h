// The pipeline graph of a run as SVG, drawn by Graphviz's dot layout in memory: one box per
// stage (id, stage type, status and time), one arrow per connection labelled "output → input",
// coloured by what happened to each stage in the run.
#pragma once

#include "graph.h"
#include "runner.h"

#include <string>

namespace pipeline {
inline namespace v0 {

// Throws pipeline::Error with Graphviz's message when the layout or rendering fails.
std::string render_graph_svg(const Graph& graph, const RunReport& run);

}  // namespace v0
}  // namespace pipeline
