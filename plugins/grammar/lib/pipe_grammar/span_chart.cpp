#include "span_chart.h"

#include <cmath>
#include <functional>
#include <limits>

namespace pipeline::grammar {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Values by (nonterminal, i, j) for 0 <= i < j <= n.
struct SpanTable {
  SpanTable(size_t nonterminals, size_t n, double fill) : n(n), v(nonterminals * (n + 1) * (n + 1), fill) {}
  double& at(size_t x, size_t i, size_t j) { return v[(x * (n + 1) + i) * (n + 1) + j]; }
  double at(size_t x, size_t i, size_t j) const { return v[(x * (n + 1) + i) * (n + 1) + j]; }
  size_t n;
  std::vector<double> v;
};

// The best unit chain X =>* Y (max product) and its first rule, by Floyd-Warshall.
struct UnitChains {
  explicit UnitChains(const GrammarRules& g) : size(g.nonterminals()) {
    best.assign(size * size, kNegInf);
    first_rule.assign(size * size, -1);
    via.assign(size * size, -1);
    for (size_t x = 0; x < size; ++x) best[x * size + x] = 0;
    const std::vector<Rule>& rules = g.rules();
    for (size_t r = 0; r < rules.size(); ++r) {
      if (!rules[r].unit()) continue;
      const size_t x = static_cast<size_t>(rules[r].lhs), y = static_cast<size_t>(rules[r].rhs[0]);
      const double lp = std::log(rules[r].probability);
      if (x != y && lp > best[x * size + y]) {
        best[x * size + y] = lp;
        first_rule[x * size + y] = static_cast<int>(r);
      }
    }
    for (size_t z = 0; z < size; ++z)
      for (size_t x = 0; x < size; ++x) {
        if (x == z || best[x * size + z] == kNegInf) continue;
        for (size_t y = 0; y < size; ++y) {
          if (y == x) continue;
          const double c = best[x * size + z] + best[z * size + y];
          if (c > best[x * size + y] + 1e-12) {
            best[x * size + y] = c;
            first_rule[x * size + y] = -1;
            via[x * size + y] = static_cast<int>(z);
          }
        }
      }
  }
  // The unit rules from x down to y, in order.
  void rules_between(size_t x, size_t y, std::vector<int>& out) const {
    if (x == y) return;
    const int z = via[x * size + y];
    if (z < 0) {
      out.push_back(first_rule[x * size + y]);
      return;
    }
    rules_between(x, static_cast<size_t>(z), out);
    rules_between(static_cast<size_t>(z), y, out);
  }
  size_t size;
  std::vector<double> best;
  std::vector<int> first_rule, via;
};

}  // namespace

double inside_log_probability(const GrammarRules& g, const std::vector<int>& words) {
  const size_t n = words.size(), nt = g.nonterminals();
  if (n == 0) return kNegInf;
  const std::vector<Rule>& rules = g.rules();
  const Eigen::MatrixXd& ru = g.unit_closure();
  SpanTable beta(nt, n, 0.0);
  std::vector<double> own(nt);   // from non-unit rules, per span
  std::vector<double> f(n + 1), fn(n + 1);
  for (size_t len = 1; len <= n; ++len)
    for (size_t i = 0; i + len <= n; ++i) {
      const size_t j = i + len;
      std::fill(own.begin(), own.end(), 0.0);
      for (const Rule& r : rules) {
        if (r.unit()) continue;
        const size_t m = r.rhs.size();
        if (m > len) continue;
        double value = 0;
        if (m == 1) {
          value = len == 1 && terminal_of(r.rhs[0]) == words[i] ? 1.0 : 0.0;
        } else {
          // f[p]: probability that the first d children derive words[i, p).
          std::fill(f.begin(), f.end(), 0.0);
          f[i] = 1;
          for (size_t d = 0; d < m; ++d) {
            std::fill(fn.begin(), fn.end(), 0.0);
            const Symbol c = r.rhs[d];
            for (size_t p = i; p < j; ++p) {
              if (f[p] == 0) continue;
              for (size_t q = p + 1; q <= j; ++q) {
                const double v = is_terminal_symbol(c) ? (q == p + 1 && terminal_of(c) == words[p] ? 1.0 : 0.0)
                                                       : beta.at(static_cast<size_t>(c), p, q);
                if (v != 0) fn[q] += f[p] * v;
              }
            }
            std::swap(f, fn);
          }
          value = f[j];
        }
        if (value != 0) own[static_cast<size_t>(r.lhs)] += r.probability * value;
      }
      for (size_t y = 0; y < nt; ++y) {
        if (own[y] == 0) continue;
        for (size_t x = 0; x < nt; ++x) {
          const double c = ru(static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(y));
          if (c != 0) beta.at(x, i, j) += c * own[y];
        }
      }
    }
  const double p = beta.at(static_cast<size_t>(g.start()), 0, n);
  return p > 0 ? std::log(p) : kNegInf;
}

std::optional<ParseTree> viterbi_parse(const GrammarRules& g, const std::vector<int>& words) {
  const size_t n = words.size(), nt = g.nonterminals();
  if (n == 0) return std::nullopt;
  const std::vector<Rule>& rules = g.rules();
  const UnitChains chains(g);
  SpanTable best(nt, n, kNegInf);  // log of the best derivation of X over the span
  SpanTable own(nt, n, kNegInf);   // the same, restricted to a non-unit first rule
  std::vector<int> own_rule(nt * (n + 1) * (n + 1), -1);
  std::vector<std::vector<size_t>> own_split(nt * (n + 1) * (n + 1));
  auto index = [&](size_t x, size_t i, size_t j) { return (x * (n + 1) + i) * (n + 1) + j; };
  auto value = [&](Symbol c, size_t p, size_t q) {
    if (is_terminal_symbol(c)) return q == p + 1 && terminal_of(c) == words[p] ? 0.0 : kNegInf;
    return best.at(static_cast<size_t>(c), p, q);
  };
  std::vector<double> f(n + 1), fn(n + 1);
  std::vector<std::vector<size_t>> back(n + 1), back_next(n + 1);
  for (size_t len = 1; len <= n; ++len)
    for (size_t i = 0; i + len <= n; ++i) {
      const size_t j = i + len;
      for (size_t r = 0; r < rules.size(); ++r) {
        const Rule& rule = rules[r];
        if (rule.unit() || rule.rhs.size() > len) continue;
        const size_t m = rule.rhs.size();
        std::fill(f.begin(), f.end(), kNegInf);
        for (auto& b : back) b.clear();
        f[i] = 0;
        for (size_t d = 0; d < m; ++d) {
          std::fill(fn.begin(), fn.end(), kNegInf);
          for (size_t p = i; p < j; ++p) {
            if (f[p] == kNegInf) continue;
            for (size_t q = p + 1; q <= j; ++q) {
              const double v = value(rule.rhs[d], p, q);
              if (v == kNegInf || f[p] + v <= fn[q]) continue;
              fn[q] = f[p] + v;
              back_next[q] = back[p];
              back_next[q].push_back(q);
            }
          }
          std::swap(f, fn);
          std::swap(back, back_next);
        }
        if (f[j] == kNegInf) continue;
        const size_t x = static_cast<size_t>(rule.lhs);
        const double lp = std::log(rule.probability) + f[j];
        if (lp > own.at(x, i, j)) {
          own.at(x, i, j) = lp;
          own_rule[index(x, i, j)] = static_cast<int>(r);
          own_split[index(x, i, j)] = back[j];
        }
      }
      for (size_t y = 0; y < nt; ++y) {
        if (own.at(y, i, j) == kNegInf) continue;
        for (size_t x = 0; x < nt; ++x) {
          const double c = chains.best[x * nt + y];
          if (c != kNegInf && c + own.at(y, i, j) > best.at(x, i, j)) best.at(x, i, j) = c + own.at(y, i, j);
        }
      }
    }
  const size_t s = static_cast<size_t>(g.start());
  if (best.at(s, 0, n) == kNegInf) return std::nullopt;

  ParseTree tree;
  tree.log_probability = best.at(s, 0, n);
  // Builds the subtree of nonterminal x over [i, j) and returns its node index.
  std::function<int(size_t, size_t, size_t)> build = [&](size_t x, size_t i, size_t j) -> int {
    size_t y_best = x;
    double v_best = kNegInf;
    for (size_t y = 0; y < nt; ++y) {
      const double c = chains.best[x * nt + y];
      if (c == kNegInf || own.at(y, i, j) == kNegInf) continue;
      if (c + own.at(y, i, j) > v_best) {
        v_best = c + own.at(y, i, j);
        y_best = y;
      }
    }
    std::vector<int> chain;
    chains.rules_between(x, y_best, chain);
    const int top = static_cast<int>(tree.nodes.size());
    int parent = -1;
    for (int r : chain) {  // unit rules x -> ... -> y_best
      const int id = static_cast<int>(tree.nodes.size());
      tree.nodes.push_back(ParseTree::Node{rules[static_cast<size_t>(r)].node, rules[static_cast<size_t>(r)].branch,
                                           static_cast<int>(i), static_cast<int>(j), {}});
      if (parent >= 0) tree.nodes[static_cast<size_t>(parent)].children.push_back(id);
      parent = id;
    }
    const int r = own_rule[index(y_best, i, j)];
    const Rule& rule = rules[static_cast<size_t>(r)];
    const int id = static_cast<int>(tree.nodes.size());
    tree.nodes.push_back(ParseTree::Node{rule.node, rule.branch, static_cast<int>(i), static_cast<int>(j), {}});
    if (parent >= 0) tree.nodes[static_cast<size_t>(parent)].children.push_back(id);
    const std::vector<size_t> split = own_split[index(y_best, i, j)];
    size_t from = i;
    for (size_t d = 0; d < rule.rhs.size(); ++d) {
      const size_t to = split[d];
      int child;
      if (is_terminal_symbol(rule.rhs[d])) {
        child = static_cast<int>(tree.nodes.size());
        tree.nodes.push_back(ParseTree::Node{g.terminal_node(terminal_of(rule.rhs[d])), -1, static_cast<int>(from),
                                             static_cast<int>(to), {}});
      } else {
        child = build(static_cast<size_t>(rule.rhs[d]), from, to);
      }
      tree.nodes[static_cast<size_t>(id)].children.push_back(child);
      from = to;
    }
    return top;
  };
  build(s, 0, n);
  return tree;
}

}  // namespace pipeline::grammar
