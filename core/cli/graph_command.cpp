// `pipe graph FILE --format dot|mermaid|json`: the pipeline as a picture, or node by node.
#include "load_graph.h"
#include "session.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>

namespace pipeline {
inline namespace v0 {
namespace {

std::string to_dot(const Graph& g) {
  std::string out = fmt::format("digraph \"{}\" {{\n  rankdir=LR;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n", g.name);
  for (const auto& n : g.nodes) out += fmt::format("  \"{}\" [label=\"{}\\n{}\"];\n", n.id, n.id, n.type->spec.name);
  // A matrix stage's elements drawn in one box labelled with its axes.
  for (const auto& m : g.matrices) {
    out += fmt::format("  subgraph \"cluster_{}\" {{\n    label=\"{}\";\n    style=dashed;\n", m.stage, m.str());
    for (const auto& id : m.ids) out += fmt::format("    \"{}\";\n", id);
    out += "  }\n";
  }
  for (const auto& n : g.nodes)
    for (size_t p = 0; p < n.inputs.size(); ++p)
      for (const Edge& e : n.inputs[p]) {
        const Node& from = g.nodes[e.node];
        out += fmt::format("  \"{}\" -> \"{}\" [label=\"{}→{}\"];\n", from.id, n.id, from.type->spec.outputs[e.port].name,
                           n.type->spec.inputs[p].name);
      }
  return out + "}\n";
}

std::string to_mermaid(const Graph& g) {
  std::string out = "flowchart LR\n";
  for (const auto& n : g.nodes) out += fmt::format("  {}[\"{}<br/>{}\"]\n", n.id, n.id, n.type->spec.name);
  for (const auto& m : g.matrices) {
    out += fmt::format("  subgraph {}[\"{}\"]\n", m.stage, m.str());
    for (const auto& id : m.ids) out += fmt::format("    {}\n", id);
    out += "  end\n";
  }
  for (const auto& n : g.nodes)
    for (size_t p = 0; p < n.inputs.size(); ++p)
      for (const Edge& e : n.inputs[p]) {
        const Node& from = g.nodes[e.node];
        out += fmt::format("  {} -->|{}| {}\n", from.id, from.type->spec.outputs[e.port].name, n.id);
      }
  return out;
}

// What each node is: the configuration run.json records, with each stage's seed beside it, so
// that two graph files can be compared node by node without running either.
std::string to_json(const Graph& g) {
  nlohmann::json out = g.resolved();
  for (const auto& n : g.nodes) out["stages"][n.id]["seed"] = n.seed;
  return out.dump(2) + "\n";
}

}  // namespace

void add_graph_command(CLI::App& app, Session& session, int& exit_code) {
  auto file = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("dot");
  auto overrides = std::make_shared<std::vector<std::string>>();
  CLI::App* graph = app.add_subcommand("graph", "Print the pipeline graph as Graphviz DOT, Mermaid or JSON");
  graph->add_option("file", *file, "The graph file (YAML)")->required()->check(CLI::ExistingFile);
  graph->add_option("--format", *format, "dot, mermaid or json (every node's configuration and seed)")
      ->check(CLI::IsMember({"dot", "mermaid", "json"}))
      ->capture_default_str();
  graph->add_option("--set", *overrides, "Override a parameter: stage.param=value");
  graph->callback([&session, &exit_code, file, format, overrides] {
    auto g = load_graph(session, *file, *overrides, GraphPurpose::Check);
    if (!g) {
      exit_code = kExitConfig;
      return;
    }
    std::fputs((*format == "dot" ? to_dot(*g) : *format == "mermaid" ? to_mermaid(*g) : to_json(*g)).c_str(), stdout);
  });
}

}  // namespace v0
}  // namespace pipeline
