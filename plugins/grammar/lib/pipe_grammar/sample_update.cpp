#include "sample_update.h"

#include "rules.h"
#include "span_chart.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>

namespace pipeline::grammar {

std::optional<ParseTree> sample_tree(const AndOrGrammar& g, std::mt19937_64& rng, size_t max_length) {
  g.validate();
  ParseTree tree;
  size_t words = 0;
  // Depth-first, left to right, so spans are known when a subtree is finished.
  struct Frame {
    int tree_node;
    size_t next_child;
  };
  std::vector<Frame> stack;
  auto open = [&](int symbol) -> bool {
    const int id = static_cast<int>(tree.nodes.size());
    tree.nodes.push_back(ParseTree::Node{symbol, -1, static_cast<int>(words), static_cast<int>(words), {}});
    if (!stack.empty()) tree.nodes[static_cast<size_t>(stack.back().tree_node)].children.push_back(id);
    const GrammarNode& n = g.nodes[static_cast<size_t>(symbol)];
    if (n.is_terminal()) {
      tree.nodes[static_cast<size_t>(id)].end = static_cast<int>(++words);
      return words <= max_length;
    }
    if (n.is_or()) {
      double total = 0;
      for (double c : n.counts) total += c;
      if (!(total > 0)) throw Error(fmt::format("grammar: Or node '{}' has no branch with a positive count", g.display_name(symbol)));
      std::uniform_real_distribution<double> u(0, total);
      const double x = u(rng);
      size_t b = 0;
      double acc = n.counts[0];
      while (b + 1 < n.counts.size() && (x >= acc || n.counts[b] == 0)) acc += n.counts[++b];
      tree.nodes[static_cast<size_t>(id)].branch = static_cast<int>(b);
      tree.log_probability += std::log(n.counts[b] / total);
    }
    stack.push_back(Frame{id, 0});
    return true;
  };
  if (!open(g.start)) return std::nullopt;
  while (!stack.empty()) {
    Frame& top = stack.back();
    const ParseTree::Node& tn = tree.nodes[static_cast<size_t>(top.tree_node)];
    const GrammarNode& n = g.nodes[static_cast<size_t>(tn.symbol)];
    const size_t wanted = n.is_or() ? 1 : n.children.size();
    if (top.next_child == wanted) {
      tree.nodes[static_cast<size_t>(top.tree_node)].end = static_cast<int>(words);
      stack.pop_back();
      continue;
    }
    const int child = n.is_or() ? n.children[static_cast<size_t>(tn.branch)] : n.children[top.next_child];
    ++top.next_child;
    if (!open(child)) return std::nullopt;
  }
  return tree;
}

std::vector<std::string> tree_words(const AndOrGrammar& g, const ParseTree& tree) {
  std::vector<std::string> out;
  for (int node : tree.leaves()) out.push_back(g.nodes[static_cast<size_t>(node)].name);
  return out;
}

UpdateResult update_counts(const AndOrGrammar& grammar, const std::vector<std::vector<std::string>>& sequences,
                           double weight) {
  if (!(weight > 0) || !std::isfinite(weight)) throw Error(fmt::format("grammar update: weight {} must be positive", weight));
  const GrammarRules rules(grammar);
  UpdateResult out{grammar, 0};
  for (size_t s = 0; s < sequences.size(); ++s) {
    std::string text;
    for (const std::string& w : sequences[s]) text += (text.empty() ? "" : " ") + w;
    std::optional<ParseTree> tree;
    try {
      tree = viterbi_parse(rules, rules.encode(sequences[s]));
    } catch (const Error& e) {
      throw Error(fmt::format("grammar update: sequence {} ('{}'): {}", s + 1, text, e.what()));
    }
    if (!tree)
      throw Error(fmt::format("grammar update: the grammar cannot parse sequence {} ('{}'); re-induce the grammar to add it",
                              s + 1, text));
    for (const ParseTree::Node& n : tree->nodes)
      if (n.branch >= 0) {
        out.grammar.nodes[static_cast<size_t>(n.symbol)].counts[static_cast<size_t>(n.branch)] += weight;
        ++out.branches_counted;
      }
  }
  return out;
}

}  // namespace pipeline::grammar
