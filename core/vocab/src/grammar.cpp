#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>
#include <pipe/vocab/grammar.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace pipeline {
inline namespace v0 {

AndOrGrammar::~AndOrGrammar() = default;
Corpus::~Corpus() = default;
ParseTrees::~ParseTrees() = default;

int AndOrGrammar::terminal(const std::string& symbol) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].is_terminal() && nodes[i].name == symbol) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> AndOrGrammar::terminal_symbols() const {
  std::vector<std::string> symbols;
  for (const GrammarNode& n : nodes)
    if (n.is_terminal()) symbols.push_back(n.name);
  return symbols;
}

double AndOrGrammar::branch_probability(int node, size_t branch) const {
  const GrammarNode& n = nodes.at(static_cast<size_t>(node));
  double total = 0;
  for (double c : n.counts) total += c;
  return total > 0 ? n.counts.at(branch) / total : 0.0;
}

std::string AndOrGrammar::display_name(int node) const {
  const GrammarNode& n = nodes.at(static_cast<size_t>(node));
  if (!n.name.empty()) return n.name;
  return fmt::format("{}{}", n.is_and() ? "And" : n.is_or() ? "Or" : "T", node);
}

size_t AndOrGrammar::count(GrammarNodeKind kind) const {
  size_t k = 0;
  for (const GrammarNode& n : nodes) k += n.kind == kind;
  return k;
}

void AndOrGrammar::validate() const {
  const int size = static_cast<int>(nodes.size());
  if (start < 0 || start >= size) throw Error(fmt::format("grammar: start symbol {} is not a node (0..{})", start, size - 1));
  if (nodes[static_cast<size_t>(start)].is_terminal())
    throw Error(fmt::format("grammar: start symbol {} is a terminal", start));
  std::set<std::string> symbols;
  for (int i = 0; i < size; ++i) {
    const GrammarNode& n = nodes[static_cast<size_t>(i)];
    if (n.is_terminal()) {
      if (!n.children.empty()) throw Error(fmt::format("grammar: terminal {} '{}' has children", i, n.name));
      if (n.name.empty()) throw Error(fmt::format("grammar: terminal {} has no symbol", i));
      if (!symbols.insert(n.name).second) throw Error(fmt::format("grammar: terminal symbol '{}' appears twice", n.name));
      continue;
    }
    if (n.children.empty()) throw Error(fmt::format("grammar: {} node {} has no children", n.is_and() ? "And" : "Or", i));
    for (int c : n.children)
      if (c < 0 || c >= size) throw Error(fmt::format("grammar: node {} has child {}, not a node (0..{})", i, c, size - 1));
    if (n.is_and() && !n.counts.empty()) throw Error(fmt::format("grammar: And node {} has branch counts", i));
    if (n.is_or()) {
      if (n.counts.size() != n.children.size())
        throw Error(fmt::format("grammar: Or node {} has {} children but {} counts", i, n.children.size(), n.counts.size()));
      for (double c : n.counts)
        if (!std::isfinite(c) || c < 0) throw Error(fmt::format("grammar: Or node {} has branch count {}", i, c));
    }
  }
}

int Corpus::symbol(const std::string& name) const {
  for (size_t i = 0; i < symbols.size(); ++i)
    if (symbols[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> Corpus::words(size_t sentence) const {
  std::vector<std::string> out;
  for (int s : sentences.at(sentence)) out.push_back(symbols.at(static_cast<size_t>(s)));
  return out;
}

std::vector<int> ParseTree::leaves() const {
  std::vector<int> out;
  if (nodes.empty()) return out;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& n = nodes[static_cast<size_t>(stack.back())];
    stack.pop_back();
    if (n.children.empty()) out.push_back(n.symbol);
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back(*it);
  }
  return out;
}

namespace {

using nlohmann::json;

json hoi_to_json(const HoiUnit& u) { return json::array({u.pre_state, u.force_type, u.post_state}); }

HoiUnit hoi_from_json(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw Error(fmt::format("{}: 'hoi' must be [pre_state, force_type, post_state]", where));
  return HoiUnit{io::json_integer<int>(j[0]), io::json_integer<int>(j[1]), io::json_integer<int>(j[2])};
}

const char* kind_name(GrammarNodeKind k) {
  return k == GrammarNodeKind::Terminal ? "terminal" : k == GrammarNodeKind::And ? "and" : "or";
}

}  // namespace

namespace vocab {

void write_grammar(const AndOrGrammar& g, const std::filesystem::path& path) {
  json nodes = json::array();
  for (const GrammarNode& n : g.nodes) {
    json j{{"kind", kind_name(n.kind)}, {"name", n.name}};
    if (!n.is_terminal()) j["children"] = n.children;
    if (n.is_or()) j["counts"] = n.counts;
    if (n.hoi) j["hoi"] = hoi_to_json(*n.hoi);
    nodes.push_back(std::move(j));
  }
  io::write_json(path, json{{"start", g.start}, {"nodes", std::move(nodes)}});
}

std::shared_ptr<const AndOrGrammar> read_grammar(const std::filesystem::path& path) {
  const json j = io::read_json(path);
  auto g = std::make_shared<AndOrGrammar>();
  try {
    g->start = io::json_integer<int>(j.at("start"));
    const json& nodes = j.at("nodes");
    for (size_t i = 0; i < nodes.size(); ++i) {
      const json& e = nodes[i];
      const std::string where = fmt::format("{}: nodes[{}]", path.string(), i);
      GrammarNode n;
      const std::string kind = e.at("kind").get<std::string>();
      if (kind == "terminal") n.kind = GrammarNodeKind::Terminal;
      else if (kind == "and") n.kind = GrammarNodeKind::And;
      else if (kind == "or") n.kind = GrammarNodeKind::Or;
      else throw Error(fmt::format("{}: kind '{}' is not terminal, and or or", where, kind));
      n.name = e.value("name", std::string());
      if (e.contains("children")) n.children = io::json_integers<int>(e.at("children"));
      if (e.contains("counts")) n.counts = e.at("counts").get<std::vector<double>>();
      if (e.contains("hoi")) n.hoi = hoi_from_json(e.at("hoi"), where);
      g->nodes.push_back(std::move(n));
    }
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not an And-Or grammar: {}", path.string(), e.what()));
  }
  try {
    g->validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
  return g;
}

void write_corpus(const Corpus& c, const std::filesystem::path& path) {
  json hoi = json::array();
  for (const auto& h : c.hoi) hoi.push_back(h ? hoi_to_json(*h) : json(nullptr));
  io::write_json(path, json{{"symbols", c.symbols}, {"hoi", hoi}, {"sentences", c.sentences}});
}

std::shared_ptr<const Corpus> read_corpus(const std::filesystem::path& path) {
  const json j = io::read_json(path);
  auto c = std::make_shared<Corpus>();
  try {
    c->symbols = j.at("symbols").get<std::vector<std::string>>();
    for (const json& h : j.value("hoi", json::array()))
      c->hoi.push_back(h.is_null() ? std::nullopt : std::optional<HoiUnit>(hoi_from_json(h, path.string())));
    c->sentences = j.at("sentences").get<std::vector<std::vector<int>>>();
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not a corpus: {}", path.string(), e.what()));
  }
  if (!c->hoi.empty() && c->hoi.size() != c->symbols.size())
    throw Error(fmt::format("{}: 'hoi' has {} entries for {} symbols", path.string(), c->hoi.size(), c->symbols.size()));
  for (size_t s = 0; s < c->sentences.size(); ++s)
    for (int w : c->sentences[s])
      if (w < 0 || w >= static_cast<int>(c->symbols.size()))
        throw Error(fmt::format("{}: sentence {} uses symbol index {}, vocabulary has {}", path.string(), s, w, c->symbols.size()));
  return c;
}

}  // namespace vocab

namespace {

void write_trees(const Value& value, const std::filesystem::path& path) {
  const auto& t = dynamic_cast<const ParseTrees&>(value);
  json trees = json::array();
  for (const ParseTree& tree : t.trees) {
    json nodes = json::array();
    for (const ParseTree::Node& n : tree.nodes)
      nodes.push_back(json{{"symbol", n.symbol}, {"branch", n.branch}, {"span", {n.begin, n.end}}, {"children", n.children}});
    trees.push_back(json{{"log_probability", tree.log_probability}, {"nodes", std::move(nodes)}});
  }
  io::write_json(path, json{{"trees", std::move(trees)}});
}

ValuePtr read_trees(const std::filesystem::path& path, int) {
  const json j = io::read_json(path);
  auto t = std::make_shared<ParseTrees>();
  try {
    for (const json& tj : j.at("trees")) {
      ParseTree tree;
      tree.log_probability = tj.at("log_probability").get<double>();
      for (const json& nj : tj.at("nodes")) {
        ParseTree::Node n;
        n.symbol = io::json_integer<int>(nj.at("symbol"));
        n.branch = io::json_integer<int>(nj.at("branch"));
        n.begin = io::json_integer<int>(nj.at("span").at(0));
        n.end = io::json_integer<int>(nj.at("span").at(1));
        n.children = io::json_integers<int>(nj.at("children"));
        tree.nodes.push_back(std::move(n));
      }
      for (const ParseTree::Node& n : tree.nodes)
        for (int c : n.children)
          if (c <= 0 || c >= static_cast<int>(tree.nodes.size()))
            throw Error(fmt::format("{}: parse tree child {} out of range", path.string(), c));
      t->trees.push_back(std::move(tree));
    }
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not parse trees: {}", path.string(), e.what()));
  }
  return t;
}

void register_grammar_types(Registry& r) {
  r.value_type<AndOrGrammar>(
      "A stochastic And-Or grammar (T-AOG): terminals (optionally hoi units), And nodes with ordered children, "
      "Or nodes with raw branch counts, a start symbol.",
      Codec{1, 1, "json",
            [](const Value& value, const std::filesystem::path& path) {
              vocab::write_grammar(dynamic_cast<const AndOrGrammar&>(value), path);
            },
            [](const std::filesystem::path& path, int) -> ValuePtr { return vocab::read_grammar(path); }});
  r.value_type<Corpus>("Sentences of terminal symbols, the input of grammar induction.",
                       Codec{1, 1, "json",
                             [](const Value& value, const std::filesystem::path& path) {
                               vocab::write_corpus(dynamic_cast<const Corpus&>(value), path);
                             },
                             [](const std::filesystem::path& path, int) -> ValuePtr { return vocab::read_corpus(path); }});
  r.value_type<ParseTrees>("Parse trees of an And-Or grammar (node indices, chosen Or branches, spans).",
                           Codec{1, 1, "json", write_trees, read_trees});
}

}  // namespace

PIPE_VOCAB_TYPES(register_grammar_types)

}  // namespace v0
}  // namespace pipeline
