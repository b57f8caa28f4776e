// The run report: report.html in the run directory, one self-contained page a researcher opens
// from disk after a run — a summary (and the error, if the run failed), the pipeline graph, each
// stage's status, time and artifacts (plots, Markdown and CSV tables), and the run record of
// run.json. Everything is inline (images as data: URIs), so the page needs no network, and a
// Content-Security-Policy forbids scripts and any outside resource. The graph is also saved as
// pipeline.svg beside it; a graph too large to draw legibly (report_graph.h) is saved as
// pipeline.dot instead, undrawn.
#pragma once

#include "graph.h"
#include "runner.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

// "ran", "cached", "failed", "skipped" (never started) or "cancelled".
const char* report_status(StageStatus status);

// Writes <run dir>/report.html and <run dir>/pipeline.svg (or .dot) and returns the page's path. `record`
// is what run.json holds. A graph Graphviz cannot draw leaves a note on the page instead.
std::filesystem::path write_report(const Graph& graph, const RunReport& run, const nlohmann::json& record);

}  // namespace v0
}  // namespace pipeline
