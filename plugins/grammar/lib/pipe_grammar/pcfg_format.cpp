#include "pcfg_format.h"

#include "text_lines.h"

#include <pipe/io.h>

#include <cmath>
#include <cstdio>
#include <map>

namespace pipeline::grammar {
namespace {

struct RuleLine {
  std::string lhs;
  std::vector<std::string> rhs;  // terminals keep their quotes
  double probability = 0;
  size_t line = 0;
};

bool is_quoted(const std::string& w) {
  return w.size() >= 3 && (w.front() == '\'' || w.front() == '"') && w.back() == w.front();
}

std::string nonterminal_name(const AndOrGrammar& g, int node) {
  const GrammarNode& n = g.nodes[static_cast<size_t>(node)];
  if (!n.name.empty()) return n.name;
  return fmt::format("{}_{}", node == g.start ? "root" : "node", node);
}

std::string symbol_text(const AndOrGrammar& g, int node) {
  const GrammarNode& n = g.nodes[static_cast<size_t>(node)];
  return n.is_terminal() ? "'" + n.name + "'" : nonterminal_name(g, node);
}

}  // namespace

std::string python_float(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", value);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

AndOrGrammar parse_pcfg(const std::string& text, const std::string& source) {
  TextLines in(source, text);
  std::vector<RuleLine> rules;
  std::vector<std::string> lhs_order;
  std::map<std::string, std::vector<size_t>> rules_of;
  while (!in.done()) {
    const std::string line = trim(in.take("a rule"));
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> w = split_words(line);
    RuleLine r;
    r.line = in.line();
    if (w.size() < 4 || w[1] != "->")
      in.fail(fmt::format("expected 'lhs -> rhs ... [probability]', found '{}'", line));
    const std::string& last = w.back();
    if (last.size() < 3 || last.front() != '[' || last.back() != ']' ||
        !parse_double(last.substr(1, last.size() - 2), r.probability))
      in.fail(fmt::format("expected the rule's probability as '[p]' at the end, found '{}'", last));
    if (r.probability < 0) in.fail(fmt::format("probability {} is negative", r.probability));
    r.lhs = w[0];
    if (is_quoted(r.lhs)) in.fail(fmt::format("the left side {} is a quoted terminal", r.lhs));
    r.rhs.assign(w.begin() + 2, w.end() - 1);
    for (const std::string& s : r.rhs)
      if ((s.front() == '\'' || s.front() == '"') && !is_quoted(s)) in.fail(fmt::format("unbalanced quotes in '{}'", s));
    if (!rules_of.count(r.lhs)) lhs_order.push_back(r.lhs);
    rules_of[r.lhs].push_back(rules.size());
    rules.push_back(std::move(r));
  }
  if (rules.empty()) throw Error(fmt::format("{}: no rules", source));

  AndOrGrammar g;
  std::map<std::string, int> node_of;  // nonterminals by name, terminals by quoted text
  for (const std::string& name : lhs_order) {
    const std::vector<size_t>& mine = rules_of[name];
    GrammarNode n;
    n.name = name;
    n.kind = mine.size() == 1 && rules[mine[0]].rhs.size() >= 2 ? GrammarNodeKind::And : GrammarNodeKind::Or;
    node_of[name] = static_cast<int>(g.nodes.size());
    g.nodes.push_back(std::move(n));
  }
  auto symbol = [&](const std::string& s, size_t line) {
    if (is_quoted(s)) {
      const std::string key = s.substr(1, s.size() - 2);
      auto it = node_of.find(s);
      if (it != node_of.end()) return it->second;
      GrammarNode t;
      t.kind = GrammarNodeKind::Terminal;
      t.name = key;
      node_of[s] = static_cast<int>(g.nodes.size());
      g.nodes.push_back(std::move(t));
      return node_of[s];
    }
    auto it = node_of.find(s);
    if (it == node_of.end())
      throw Error(fmt::format("{}: line {}: nonterminal '{}' is used but has no rule (terminals must be quoted)", source, line, s));
    return it->second;
  };
  for (const std::string& name : lhs_order) {
    const int id = node_of[name];
    for (size_t ri : rules_of[name]) {
      const RuleLine& r = rules[ri];
      std::vector<int> rhs;
      for (const std::string& s : r.rhs) rhs.push_back(symbol(s, r.line));
      GrammarNode& n = g.nodes[static_cast<size_t>(id)];
      if (n.is_and()) {
        n.children = rhs;
      } else if (rhs.size() == 1) {
        n.children.push_back(rhs[0]);
        n.counts.push_back(r.probability);
      } else {
        GrammarNode branch;
        branch.kind = GrammarNodeKind::And;
        branch.children = rhs;
        const int b = static_cast<int>(g.nodes.size());
        g.nodes.push_back(std::move(branch));
        g.nodes[static_cast<size_t>(id)].children.push_back(b);
        g.nodes[static_cast<size_t>(id)].counts.push_back(r.probability);
      }
    }
  }
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    GrammarNode& n = g.nodes[i];
    if (!n.is_or()) continue;
    double total = 0;
    for (double c : n.counts) total += c;
    if (!(total > 0)) throw Error(fmt::format("{}: the rules of '{}' have probabilities summing to 0", source, n.name));
    for (double& c : n.counts) c /= total;
  }
  g.start = node_of[lhs_order.front()];
  g.validate();
  return g;
}

AndOrGrammar read_pcfg(const std::filesystem::path& path) { return parse_pcfg(io::read_file(path), path.string()); }

std::string format_pcfg(const AndOrGrammar& g) {
  g.validate();
  std::vector<int> order{g.start};
  for (size_t i = 0; i < g.nodes.size(); ++i)
    if (!g.nodes[i].is_terminal() && static_cast<int>(i) != g.start) order.push_back(static_cast<int>(i));
  std::vector<std::string> lines;
  for (int id : order) {
    const GrammarNode& n = g.nodes[static_cast<size_t>(id)];
    const std::string lhs = nonterminal_name(g, id);
    if (n.is_and()) {
      std::string rhs;
      for (int c : n.children) rhs += " " + symbol_text(g, c);
      lines.push_back(fmt::format("{} ->{} [1.0]", lhs, rhs));
    } else {
      for (size_t b = 0; b < n.children.size(); ++b)
        lines.push_back(fmt::format("{} -> {} [{}]", lhs, symbol_text(g, n.children[b]), python_float(g.branch_probability(id, b))));
    }
  }
  std::string out;
  for (size_t i = 0; i < lines.size(); ++i) out += lines[i] + (i + 1 < lines.size() ? "\n" : "");
  return out;
}

}  // namespace pipeline::grammar
