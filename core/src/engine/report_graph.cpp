#include "report_graph.h"

#include "report.h"
#include "report_html.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <gvc.h>

#include <dlfcn.h>

#include <functional>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <vector>

namespace pipeline {
inline namespace v0 {
namespace {

// Graphviz keeps global state (error handler, string dictionaries): one drawing at a time.
std::mutex graphviz_mutex;
std::string graphviz_errors;

// The two Graphviz plugins a drawing needs: the dot layout and the core renderers (SVG). They
// are loaded by hand instead of through Graphviz's plugin configuration, which would also
// bring the Pango text layout: that plugin keeps a pointer to a font name owned by the first
// context and reads it after the context is freed (a use-after-free AddressSanitizer reports),
// and it ties the layout to the fonts installed. Without it Graphviz sizes text from its own
// font metrics: the same SVG on every machine.
const lt_symlist_t* graphviz_plugins() {
  static const std::vector<lt_symlist_t> symbols = [] {
    std::vector<lt_symlist_t> list;
    struct Plugin {
      const char* name;
      const char* symbol;
    };
    for (const Plugin& plugin : {Plugin{"core", "gvplugin_core_LTX_library"}, Plugin{"dot_layout", "gvplugin_dot_layout_LTX_library"}}) {
      const std::string file =
          fmt::format("{}/libgvplugin_{}.so.{}", PIPE_GRAPHVIZ_PLUGIN_DIR, plugin.name, PIPE_GRAPHVIZ_PLUGIN_VERSION);
      void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept for the life of the process
      if (!library) throw Error(fmt::format("cannot load the Graphviz plugin {}: {}", file, dlerror()));
      void* entry = dlsym(library, plugin.symbol);
      if (!entry) throw Error(fmt::format("{} has no symbol {}", file, plugin.symbol));
      list.push_back({plugin.symbol, entry});
    }
    list.push_back({nullptr, nullptr});
    return list;
  }();
  return symbols.data();
}

int collect_error(char* message) {
  graphviz_errors += message;
  return 0;
}

struct Style {
  const char* fill;
  const char* border;
  const char* extra;  // added to "rounded,filled"
};

Style style_of(StageStatus status) {
  switch (status) {
    case StageStatus::Ran: return {"#e3f4e6", "#2e7d32", ""};
    case StageStatus::Cached: return {"#e4edfb", "#3367c0", ",dashed"};
    case StageStatus::Failed: return {"#fde3e3", "#c62828", ",bold"};
    case StageStatus::Cancelled: return {"#fff1dc", "#d9822b", ""};
    case StageStatus::NotRun: break;
  }
  return {"#f1f1f1", "#9e9e9e", ",dotted"};
}

// A plain label, one line per string. Graphviz reads backslash escapes in labels (\N for the
// node name, ...), so backslashes are doubled; its SVG output escapes the text for XML.
// (HTML-like labels would allow bold ids, but Graphviz's HTML label parser leaks.)
std::string label(std::initializer_list<std::string> lines) {
  std::string out;
  for (const std::string& line : lines) {
    if (&line != lines.begin()) out += "\\n";
    for (char c : line) out += c == '\\' ? std::string("\\\\") : std::string(1, c);
  }
  return out;
}

using Attributes = std::vector<std::pair<const char*, std::string>>;

// The drawing's content, apart from how it is handed to Graphviz: laid out through cgraph, or
// written as DOT text (which cgraph would take 10 µs a stage to build and write).
struct Drawing {
  Attributes graph;
  std::vector<std::pair<std::string, Attributes>> nodes;  // id, attributes
  struct Arrow {
    size_t from, to;
    Attributes attributes;
  };
  std::vector<Arrow> arrows;
};

Drawing describe(const Graph& graph, const RunReport& run) {
  Drawing d;
  // Left to right reads best for a short chain; a larger graph drawn top to bottom keeps a
  // readable size on a page that scrolls down.
  d.graph = {{"rankdir", graph.nodes.size() > 8 ? "TB" : "LR"}, {"bgcolor", "transparent"}, {"nodesep", "0.3"}, {"fontname", "Helvetica"}};
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Node& node = graph.nodes[i];
    const StageReport& stage = run.stages.at(i);
    const Style style = style_of(stage.status);
    std::string status = report_status(stage.status);
    if (stage.status == StageStatus::Ran || stage.status == StageStatus::Failed)
      status += " · " + duration_text(stage.seconds);
    d.nodes.push_back({node.id,
                       {{"shape", "box"},
                        {"style", std::string("rounded,filled") + style.extra},
                        {"fillcolor", style.fill},
                        {"color", style.border},
                        {"penwidth", stage.status == StageStatus::Failed ? "2.5" : "1.2"},
                        {"fontname", "Helvetica"},
                        {"margin", "0.15,0.06"},
                        {"fontsize", "11"},
                        {"label", label({node.id, node.type->spec.name, status})}}});
  }
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Node& node = graph.nodes[i];
    for (size_t p = 0; p < node.inputs.size(); ++p)
      for (const Edge& e : node.inputs[p])
        d.arrows.push_back({e.node, i,
                            {{"fontname", "Helvetica"},
                             {"fontsize", "9"},
                             {"color", "#555555"},
                             {"fontcolor", "#444444"},
                             {"label", label({graph.nodes[e.node].type->spec.outputs[e.port].name + " → " + node.type->spec.inputs[p].name})}}});
  }
  return d;
}

// cgraph takes char* everywhere but copies what it keeps.
void set(void* object, const char* name, const std::string& value) {
  std::string n = name, v = value, empty;
  agsafeset(object, n.data(), v.data(), empty.data());
}

using GraphPtr = std::unique_ptr<Agraph_t, int (*)(Agraph_t*)>;

// The drawing in cgraph, for a layout; the caller holds graphviz_mutex.
GraphPtr to_cgraph(const std::string& name, const Drawing& d, const std::function<Error(const char*)>& fail) {
  std::string graph_name = name;
  GraphPtr g(agopen(graph_name.data(), Agdirected, nullptr), agclose);
  if (!g) throw fail("create");
  for (const auto& [key, value] : d.graph) set(g.get(), key, value);
  std::vector<Agnode_t*> nodes;
  for (const auto& [id, attributes] : d.nodes) {
    std::string node_name = id;
    nodes.push_back(agnode(g.get(), node_name.data(), 1));
    for (const auto& [key, value] : attributes) set(nodes.back(), key, value);
  }
  for (const auto& arrow : d.arrows) {
    Agedge_t* edge = agedge(g.get(), nodes[arrow.from], nodes[arrow.to], nullptr, 1);
    for (const auto& [key, value] : arrow.attributes) set(edge, key, value);
  }
  return g;
}

// A DOT string literal, quoted as cgraph's own writer quotes it. (agstrcanon would take the
// string for an HTML label when the bytes before it happen to say so: it expects cgraph's own
// strings.) agcanon's buffer is cgraph's: the caller holds graphviz_mutex.
std::string quoted(const std::string& text) {
  std::string in = text;
  return agcanon(in.data(), 0);
}

std::string attribute_list(const Attributes& attributes) {
  std::string out = "[";
  for (const auto& [key, value] : attributes) out += fmt::format("{}{}={}", out.size() > 1 ? ", " : "", key, quoted(value));
  return out + "]";
}

std::string to_dot(const std::string& name, const Drawing& d) {
  std::string out = fmt::format("digraph {} {{\n  graph {};\n", quoted(name), attribute_list(d.graph));
  for (const auto& [id, attributes] : d.nodes) out += fmt::format("  {} {};\n", quoted(id), attribute_list(attributes));
  for (const auto& arrow : d.arrows)
    out += fmt::format("  {} -> {} {};\n", quoted(d.nodes[arrow.from].first), quoted(d.nodes[arrow.to].first),
                       attribute_list(arrow.attributes));
  return out + "}\n";
}

// Starts a drawing: Graphviz's errors collected for `fail`.
std::function<Error(const char*)> start_collecting_errors() {
  graphviz_errors.clear();
  agseterr(AGERR);
  agseterrf(collect_error);
  return [](const char* what) {
    return Error(fmt::format("Graphviz could not {} the pipeline graph{}{}", what, graphviz_errors.empty() ? "" : ": ",
                             graphviz_errors));
  };
}

}  // namespace

std::string render_graph_svg(const Graph& graph, const RunReport& run) {
  std::lock_guard<std::mutex> lock(graphviz_mutex);
  const auto fail = start_collecting_errors();
  std::unique_ptr<GVC_t, int (*)(GVC_t*)> gvc(gvContextPlugins(graphviz_plugins(), 0), gvFreeContext);
  if (!gvc) throw fail("create");
  GraphPtr g = to_cgraph(graph.name, describe(graph, run), fail);
  if (gvLayout(gvc.get(), g.get(), "dot") != 0) {
    gvFreeLayout(gvc.get(), g.get());
    throw fail("lay out");
  }
  char* data = nullptr;
  unsigned length = 0;
  const int rendered = gvRenderData(gvc.get(), g.get(), "svg", &data, &length);
  std::string svg = rendered == 0 && data ? std::string(data, length) : std::string();
  gvFreeRenderData(data);
  gvFreeLayout(gvc.get(), g.get());
  if (svg.empty()) throw fail("render");
  return svg;
}

std::string graph_dot(const Graph& graph, const RunReport& run) {
  const Drawing d = describe(graph, run);
  std::lock_guard<std::mutex> lock(graphviz_mutex);  // for agcanon's buffer
  return to_dot(graph.name, d);
}

}  // namespace v0
}  // namespace pipeline
