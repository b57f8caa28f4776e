// The pipeline graph of a run as SVG, drawn by Graphviz's dot layout in memory: one box per
// stage (id, stage type, status and time), one arrow per connection labelled "output → input",
// coloured by what happened to each stage in the run. Above kMaxDrawnStages the report does not
// draw it: the same graph is saved as Graphviz DOT source instead, which takes no layout.
#pragma once

#include "graph.h"
#include "runner.h"

#include <cstddef>
#include <string>

namespace pipeline {
inline namespace v0 {

// The largest graph the report draws. Beyond it a drawing is no use on the page (the page is
// 1120 px wide: a 100-wide fan-out gets 11 px per box, a 100-stage chain is 7000 px tall) and
// costs more than running the stages (dot's layout grows faster than the stage count: bench_engine
// BM_DrawGraph_*).
constexpr size_t kMaxDrawnStages = 100;

// Throws pipeline::Error with Graphviz's message when the layout or rendering fails.
std::string render_graph_svg(const Graph& graph, const RunReport& run);

// The same graph, with the same labels and colours, as DOT source (no layout); `dot -Tsvg`
// draws it.
std::string graph_dot(const Graph& graph, const RunReport& run);

}  // namespace v0
}  // namespace pipeline
