#include "dot_format.h"

#include <fmt/format.h>

namespace pipeline::grammar {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string format_dot(const AndOrGrammar& g, const std::string& title) {
  g.validate();
  std::string out = fmt::format("digraph \"{}\" {{\n  rankdir=TB;\n  node [fontname=\"Helvetica\"];\n", escape(title));
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const GrammarNode& n = g.nodes[i];
    const int id = static_cast<int>(i);
    std::string label = escape(g.display_name(id));
    if (n.is_terminal()) {
      out += fmt::format("  n{} [shape=box, style=filled, fillcolor=\"#e8f0fe\", label=\"{}\"];\n", i, label);
    } else if (n.is_and()) {
      out += fmt::format("  n{} [shape=ellipse, ordering=out, label=\"AND\\n{}\"{}];\n", i, label,
                         id == g.start ? ", peripheries=2" : "");
    } else {
      out += fmt::format("  n{} [shape=diamond, label=\"OR\\n{}\"{}];\n", i, label, id == g.start ? ", peripheries=2" : "");
    }
  }
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const GrammarNode& n = g.nodes[i];
    if (n.is_and()) {
      for (size_t k = 0; k < n.children.size(); ++k)
        out += fmt::format("  n{} -> n{} [label=\"{}\"];\n", i, n.children[k], k + 1);
      // Invisible edges between consecutive children keep them left to right on one rank.
      if (n.children.size() > 1) {
        out += "  { rank=same; ";
        for (size_t k = 0; k + 1 < n.children.size(); ++k)
          if (n.children[k] != n.children[k + 1]) out += fmt::format("n{} -> n{} [style=invis]; ", n.children[k], n.children[k + 1]);
        out += "}\n";
      }
    } else if (n.is_or()) {
      for (size_t k = 0; k < n.children.size(); ++k)
        out += fmt::format("  n{} -> n{} [style=dashed, label=\"{:.3g}\"];\n", i, n.children[k],
                           g.branch_probability(static_cast<int>(i), k));
    }
  }
  out += "}\n";
  return out;
}

}  // namespace pipeline::grammar
