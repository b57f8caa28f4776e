#include "report_graph.h"

#include "report.h"
#include "report_html.h"

#include <pipe/error.h>

#include <fmt/format.h>
#include <gvc.h>

#include <dlfcn.h>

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

// cgraph takes char* everywhere but copies what it keeps.
void set(void* object, const char* name, const std::string& value) {
  std::string n = name, v = value, empty;
  agsafeset(object, n.data(), v.data(), empty.data());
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

}  // namespace

std::string render_graph_svg(const Graph& graph, const RunReport& run) {
  std::lock_guard<std::mutex> lock(graphviz_mutex);
  graphviz_errors.clear();
  agseterr(AGERR);
  agseterrf(collect_error);
  auto fail = [](const char* what) {
    return Error(fmt::format("Graphviz could not {} the pipeline graph{}{}", what, graphviz_errors.empty() ? "" : ": ",
                             graphviz_errors));
  };

  std::unique_ptr<GVC_t, int (*)(GVC_t*)> gvc(gvContextPlugins(graphviz_plugins(), 0), gvFreeContext);
  std::string name = graph.name;
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> g(agopen(name.data(), Agdirected, nullptr), agclose);
  if (!gvc || !g) throw fail("create");
  // Left to right reads best for a short chain; a larger graph drawn top to bottom keeps a
  // readable size on a page that scrolls down.
  set(g.get(), "rankdir", graph.nodes.size() > 8 ? "TB" : "LR");
  set(g.get(), "bgcolor", "transparent");
  set(g.get(), "nodesep", "0.3");
  set(g.get(), "fontname", "Helvetica");

  std::vector<Agnode_t*> nodes;
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Node& node = graph.nodes[i];
    const StageReport& stage = run.stages.at(i);
    std::string id = node.id;
    Agnode_t* n = agnode(g.get(), id.data(), 1);
    nodes.push_back(n);
    const Style style = style_of(stage.status);
    set(n, "shape", "box");
    set(n, "style", std::string("rounded,filled") + style.extra);
    set(n, "fillcolor", style.fill);
    set(n, "color", style.border);
    set(n, "penwidth", stage.status == StageStatus::Failed ? "2.5" : "1.2");
    set(n, "fontname", "Helvetica");
    set(n, "margin", "0.15,0.06");
    set(n, "fontsize", "11");
    std::string status = report_status(stage.status);
    if (stage.status == StageStatus::Ran || stage.status == StageStatus::Failed)
      status += " · " + duration_text(stage.seconds);
    set(n, "label", label({node.id, node.type->spec.name, status}));
  }
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Node& node = graph.nodes[i];
    for (size_t p = 0; p < node.inputs.size(); ++p)
      for (const Edge& e : node.inputs[p]) {
        Agedge_t* edge = agedge(g.get(), nodes[e.node], nodes[i], nullptr, 1);
        set(edge, "fontname", "Helvetica");
        set(edge, "fontsize", "9");
        set(edge, "color", "#555555");
        set(edge, "fontcolor", "#444444");
        set(edge, "label", label({graph.nodes[e.node].type->spec.outputs[e.port].name + " → " + node.type->spec.inputs[p].name}));
      }
  }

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

}  // namespace v0
}  // namespace pipeline
