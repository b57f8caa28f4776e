#include "jaog_format.h"

#include "text_lines.h"

#include <pipe/io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

namespace pipeline::grammar {
namespace {

const char* kRelation = "aog.app.sequence.FollowingRelation";
const char* kCombiner = "aog.app.sequence.SequenceCombiner";

long header_value(TextLines& in, const std::string& key) {
  const std::vector<std::string> w = split_words(in.take("'" + key + " <number>'"));
  long v = 0;
  if (w.size() != 2 || w[0] != key || !parse_int(w[1], v) || v < 0)
    in.fail(fmt::format("expected '{} <number>'", key));
  return v;
}

void expect_line(TextLines& in, const std::string& expected, const std::string& why = {}) {
  if (trim(in.take("'" + expected + "'")) != expected) in.fail(fmt::format("expected '{}'{}", expected, why));
}

// "<id><TAB>rest": checks the id and returns rest.
std::string entry_body(TextLines& in, long id, const std::string& what) {
  const std::string& line = in.take(fmt::format("{} {}", what, id));
  const size_t tab = line.find('\t');
  long got = -1;
  if (tab == std::string::npos || !parse_int(line.substr(0, tab), got))
    in.fail(fmt::format("expected '{}<TAB>...' for {} {}", id, what, id));
  if (got != id) in.fail(fmt::format("expected {} id {}, found {} (ids must be consecutive)", what, id, got));
  return line.substr(tab + 1);
}

// Reads "[a b c ]" at `pos`, returning the words inside and moving pos past ']'.
std::vector<std::string> bracket_list(TextLines& in, const std::string& body, size_t& pos, const std::string& what) {
  while (pos < body.size() && body[pos] == ' ') ++pos;
  if (pos >= body.size() || body[pos] != '[') in.fail(fmt::format("expected '[' starting the {}", what));
  const size_t close = body.find(']', pos);
  if (close == std::string::npos) in.fail(fmt::format("expected ']' closing the {}", what));
  std::vector<std::string> words = split_words(body.substr(pos + 1, close - pos - 1));
  pos = close + 1;
  return words;
}

std::vector<int> node_ids(TextLines& in, const std::vector<std::string>& words, long node_count, const std::string& what) {
  std::vector<int> ids;
  for (const std::string& w : words) {
    long v = 0;
    if (!parse_int(w, v) || v < 0 || v >= node_count)
      in.fail(fmt::format("expected node ids 0..{} in the {}, found '{}'", node_count - 1, what, w));
    ids.push_back(static_cast<int>(v));
  }
  return ids;
}

// Temporal order from `<i,j>` relations (child j right after child i): must be one chain.
std::vector<int> chain_order(TextLines& in, const std::vector<std::string>& relations, size_t k) {
  if (k == 1 && relations.empty()) return {0};
  std::vector<int> next(k, -1), prev(k, -1);
  for (const std::string& r : relations) {
    long i = -1, j = -1;
    const size_t comma = r.find(',');
    const size_t close = r.find('>');
    if (r.size() < 5 || r[0] != '<' || comma == std::string::npos || close == std::string::npos ||
        !parse_int(r.substr(1, comma - 1), i) || !parse_int(r.substr(comma + 1, close - comma - 1), j) ||
        r.substr(close + 1) != ":()")
      in.fail(fmt::format("expected a relation '<i,j>:()', found '{}'", r));
    if (i < 0 || j < 0 || i >= static_cast<long>(k) || j >= static_cast<long>(k) || i == j)
      in.fail(fmt::format("relation '{}' refers to a child outside 0..{}", r, k - 1));
    if (next[static_cast<size_t>(i)] >= 0 || prev[static_cast<size_t>(j)] >= 0)
      in.fail(fmt::format("relation '{}' gives a child two successors or two predecessors", r));
    next[static_cast<size_t>(i)] = static_cast<int>(j);
    prev[static_cast<size_t>(j)] = static_cast<int>(i);
  }
  std::vector<int> order;
  int head = -1;
  for (size_t c = 0; c < k; ++c)
    if (prev[c] < 0) {
      if (head >= 0) in.fail("the relations do not order the children in one chain (two first children)");
      head = static_cast<int>(c);
    }
  for (int c = head; c >= 0 && order.size() <= k; c = next[static_cast<size_t>(c)]) order.push_back(c);
  if (order.size() != k) in.fail("the relations do not order all children in one chain");
  return order;
}

bool sentence_level(const AndOrGrammar& g, const GrammarNode& n) {
  return std::none_of(n.children.begin(), n.children.end(),
                      [&](int c) { return g.nodes[static_cast<size_t>(c)].is_or(); });
}

}  // namespace

std::string java_double(double value) {
  if (value == 0) return std::signbit(value) ? "-0.0" : "0.0";
  if (!std::isfinite(value)) return std::isnan(value) ? "NaN" : (value > 0 ? "Infinity" : "-Infinity");
  // Shortest digits that read back as the same double.
  char buf[64];
  int precision = 1;
  for (; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*e", precision - 1, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  std::string s(buf);
  const bool negative = s[0] == '-';
  if (negative) s.erase(0, 1);
  const size_t e = s.find('e');
  const int exponent = std::atoi(s.c_str() + e + 1);
  std::string digits = s.substr(0, e);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  std::string out;
  const double magnitude = std::fabs(value);
  if (magnitude >= 1e-3 && magnitude < 1e7) {
    if (exponent >= 0) {
      std::string integer = digits.substr(0, std::min(digits.size(), static_cast<size_t>(exponent) + 1));
      while (integer.size() < static_cast<size_t>(exponent) + 1) integer += '0';
      std::string fraction = digits.size() > integer.size() ? digits.substr(integer.size()) : "0";
      out = integer + "." + fraction;
    } else {
      out = "0." + std::string(static_cast<size_t>(-exponent - 1), '0') + digits;
    }
  } else {
    out = digits.substr(0, 1) + "." + (digits.size() > 1 ? digits.substr(1) : "0") + "E" + std::to_string(exponent);
  }
  return negative ? "-" + out : out;
}

AndOrGrammar parse_jaog_grammar(const std::string& text, const std::string& source) {
  TextLines in(source, text);
  const long terminals = header_value(in, "Terminal#");
  const long ands = header_value(in, "AndNode#");
  const long ors = header_value(in, "OrNode#");
  const long start = header_value(in, "StartSymbol");
  // Every node is one line: counts beyond the lines left are refused before anything is sized by
  // them (fuzz_jaog_grammar: "OrNode# 7888884" allocated millions of nodes, larger ones overflow).
  const long lines_left = static_cast<long>(in.remaining());
  if (terminals > lines_left || ands > lines_left || ors > lines_left || terminals + ands + ors > lines_left)
    in.fail(fmt::format("the header announces {} terminals, {} And nodes and {} Or nodes, but only {} lines follow",
                        terminals, ands, ors, lines_left));
  const long total = terminals + ands + ors;
  if (start < terminals || start >= total)
    in.fail(fmt::format("StartSymbol {} is not a nonterminal id ({}..{})", start, terminals, total - 1));
  expect_line(in, kRelation, " (only sequence grammars with the following relation are supported)");
  expect_line(in, kCombiner, " (only sequence grammars are supported)");

  AndOrGrammar g;
  g.nodes.resize(static_cast<size_t>(total));
  g.start = static_cast<int>(start);
  expect_line(in, "Terminals");
  for (long id = 0; id < terminals; ++id) {
    GrammarNode& n = g.nodes[static_cast<size_t>(id)];
    n.kind = GrammarNodeKind::Terminal;
    n.name = entry_body(in, id, "terminal");
    if (n.name.empty()) in.fail(fmt::format("terminal {} has an empty name", id));
  }
  expect_line(in, "AndNodes");
  std::vector<std::vector<std::string>> relations(static_cast<size_t>(total));
  for (long id = terminals; id < terminals + ands; ++id) {
    GrammarNode& n = g.nodes[static_cast<size_t>(id)];
    n.kind = GrammarNodeKind::And;
    const std::string body = entry_body(in, id, "And node");
    size_t pos = 0;
    n.children = node_ids(in, bracket_list(in, body, pos, "And node's children"), total, "And node's children");
    if (n.children.empty()) in.fail(fmt::format("And node {} has no children", id));
    relations[static_cast<size_t>(id)] = bracket_list(in, body, pos, "And node's relations");
    if (!bracket_list(in, body, pos, "And node's third list").empty())
      in.fail("expected an empty third list '[]' after the relations");
    if (!trim(body.substr(pos)).empty()) in.fail("unexpected text after the And node's lists");
    const std::vector<int> order = chain_order(in, relations[static_cast<size_t>(id)], n.children.size());
    std::vector<int> ordered;
    for (int c : order) ordered.push_back(n.children[static_cast<size_t>(c)]);
    n.children = std::move(ordered);
  }
  expect_line(in, "OrNodes");
  for (long id = terminals + ands; id < total; ++id) {
    GrammarNode& n = g.nodes[static_cast<size_t>(id)];
    n.kind = GrammarNodeKind::Or;
    const std::string body = entry_body(in, id, "Or node");
    size_t pos = 0;
    n.children = node_ids(in, bracket_list(in, body, pos, "Or node's children"), total, "Or node's children");
    for (const std::string& w : bracket_list(in, body, pos, "Or node's counts")) {
      double c = 0;
      if (!parse_double(w, c) || c < 0) in.fail(fmt::format("expected a non-negative count, found '{}'", w));
      n.counts.push_back(c);
    }
    if (n.counts.size() != n.children.size())
      in.fail(fmt::format("Or node {} has {} children but {} counts", id, n.children.size(), n.counts.size()));
    if (n.children.empty()) in.fail(fmt::format("Or node {} has no children", id));
    if (!trim(body.substr(pos)).empty()) in.fail("unexpected text after the Or node's counts");
  }
  in.skip_blank();
  if (!in.done()) {
    in.take("");
    in.fail("unexpected text after the last Or node");
  }
  // jAOG lists the children of sentence-level nodes sorted by id; the relations alone carry their
  // order. Learned nodes list them in order already, which the chain above reproduces.
  try {
    g.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
  return g;
}

AndOrGrammar read_jaog_grammar(const std::filesystem::path& path) {
  return parse_jaog_grammar(io::read_file(path), path.string());
}

std::string format_jaog_grammar(const AndOrGrammar& g) {
  g.validate();
  // jAOG numbers terminals, then And nodes, then Or nodes.
  std::vector<int> order;
  for (GrammarNodeKind kind : {GrammarNodeKind::Terminal, GrammarNodeKind::And, GrammarNodeKind::Or})
    for (size_t i = 0; i < g.nodes.size(); ++i)
      if (g.nodes[i].kind == kind) order.push_back(static_cast<int>(i));
  std::vector<int> id(g.nodes.size());
  for (size_t k = 0; k < order.size(); ++k) id[static_cast<size_t>(order[k])] = static_cast<int>(k);

  std::string out = fmt::format("Terminal# {}\nAndNode# {}\nOrNode# {}\nStartSymbol {}\n{}\n{}\n",
                                g.count(GrammarNodeKind::Terminal), g.count(GrammarNodeKind::And),
                                g.count(GrammarNodeKind::Or), id[static_cast<size_t>(g.start)], kRelation, kCombiner);
  out += "Terminals\n";
  for (int i : order)
    if (g.nodes[static_cast<size_t>(i)].is_terminal()) out += fmt::format("{}\t{}\n", id[static_cast<size_t>(i)], g.nodes[static_cast<size_t>(i)].name);
  out += "AndNodes\n";
  for (int i : order) {
    const GrammarNode& n = g.nodes[static_cast<size_t>(i)];
    if (!n.is_and()) continue;
    // position[k]: temporal position of the k-th listed child.
    std::vector<size_t> listed(n.children.size());
    std::iota(listed.begin(), listed.end(), 0);
    if (sentence_level(g, n))
      std::stable_sort(listed.begin(), listed.end(), [&](size_t a, size_t b) {
        return id[static_cast<size_t>(n.children[a])] < id[static_cast<size_t>(n.children[b])];
      });
    std::string kids, rels;
    for (size_t p : listed) kids += fmt::format("{} ", id[static_cast<size_t>(n.children[p])]);
    for (size_t a = 0; a < listed.size(); ++a)
      for (size_t b = 0; b < listed.size(); ++b)
        if (listed[b] == listed[a] + 1) rels += fmt::format("<{},{}>:() ", a, b);
    out += fmt::format("{}\t[{}][{}][]\n", id[static_cast<size_t>(i)], kids, rels);
  }
  out += "OrNodes\n";
  for (int i : order) {
    const GrammarNode& n = g.nodes[static_cast<size_t>(i)];
    if (!n.is_or()) continue;
    std::string kids, counts;
    for (int c : n.children) kids += fmt::format("{} ", id[static_cast<size_t>(c)]);
    for (double c : n.counts) counts += java_double(c) + " ";
    out += fmt::format("{}\t[{}] [{}]\n", id[static_cast<size_t>(i)], kids, counts);
  }
  return out;
}

Corpus parse_jaog_corpus(const std::string& text, const std::string& source) {
  TextLines in(source, text);
  Corpus c;
  long terminals = 0;
  if (!parse_int(trim(in.take("the number of terminals")), terminals) || terminals <= 0)
    in.fail("expected the number of terminals (a positive integer)");
  for (long t = 0; t < terminals; ++t) {
    const std::string name = trim(in.take(fmt::format("terminal {} of {}", t + 1, terminals)));
    if (name.empty()) in.fail(fmt::format("expected the name of terminal {} of {}, found an empty line", t + 1, terminals));
    if (c.symbol(name) >= 0) in.fail(fmt::format("terminal '{}' is listed twice", name));
    c.symbols.push_back(name);
  }
  if (!trim(in.take("a blank line after the terminals")).empty())
    in.fail(fmt::format("expected a blank line after the {} terminals", terminals));
  long sentences = 0;
  if (!parse_int(trim(in.take("the number of sentences")), sentences) || sentences < 0)
    in.fail("expected the number of sentences (a non-negative integer)");
  for (long s = 0; s < sentences; ++s) {
    const std::string line = in.take(fmt::format("sentence {} of {}", s + 1, sentences));
    std::vector<std::string> w = split_words(line);
    // Tokens are "index [start end]": three words each.
    if (w.empty()) in.fail(fmt::format("sentence {} is empty", s + 1));
    if (w.size() % 3 != 0) in.fail("expected tokens 'index [start end]'");
    std::vector<int> sentence;
    long previous_end = -1;
    for (size_t k = 0; k < w.size(); k += 3) {
      long index = -1, begin = -1, end = -1;
      const bool ok = parse_int(w[k], index) && w[k + 1].size() > 1 && w[k + 1][0] == '[' &&
                      parse_int(w[k + 1].substr(1), begin) && w[k + 2].size() > 1 && w[k + 2].back() == ']' &&
                      parse_int(w[k + 2].substr(0, w[k + 2].size() - 1), end);
      if (!ok) in.fail(fmt::format("token {}: expected 'index [start end]', found '{} {} {}'", k / 3 + 1, w[k], w[k + 1], w[k + 2]));
      if (index < 0 || index >= terminals)
        in.fail(fmt::format("token {}: terminal index {} is not in 0..{}", k / 3 + 1, index, terminals - 1));
      if (end < begin || (previous_end >= 0 && begin != previous_end + 1))
        in.fail(fmt::format("token {}: span [{} {}] does not follow the previous token's end {}", k / 3 + 1, begin, end, previous_end));
      previous_end = end;
      sentence.push_back(static_cast<int>(index));
    }
    c.sentences.push_back(std::move(sentence));
  }
  in.skip_blank();
  if (!in.done()) {
    in.take("");
    in.fail(fmt::format("unexpected text after the {} sentences", sentences));
  }
  return c;
}

Corpus read_jaog_corpus(const std::filesystem::path& path) { return parse_jaog_corpus(io::read_file(path), path.string()); }

std::string format_jaog_corpus(const Corpus& c) {
  std::string out = fmt::format("{}\n", c.symbols.size());
  for (const std::string& s : c.symbols) out += s + "\n";
  out += fmt::format("\n{}\n", c.sentences.size());
  for (const std::vector<int>& sentence : c.sentences) {
    for (size_t i = 0; i < sentence.size(); ++i) out += fmt::format("{} [{} {}] ", sentence[i], i, i);
    out += "\n";
  }
  return out;
}

std::map<long, std::string> read_symbol_mapping(const std::filesystem::path& path) {
  TextLines in(path.string(), io::read_file(path));
  std::map<long, std::string> mapping;
  while (!in.done()) {
    const std::string line = trim(in.take("a 'name,id' line"));
    if (line.empty()) continue;
    const size_t comma = line.rfind(',');
    long id = 0;
    if (comma == std::string::npos || comma == 0 || !parse_int(trim(line.substr(comma + 1)), id))
      in.fail(fmt::format("expected 'name,id', found '{}'", line));
    if (!mapping.emplace(id, trim(line.substr(0, comma))).second) in.fail(fmt::format("id {} appears twice", id));
  }
  return mapping;
}

namespace {
std::string mapped(const std::string& symbol, const std::map<long, std::string>& mapping, long offset,
                   const std::string& source) {
  long v = 0;
  if (!parse_int(symbol, v)) throw Error(fmt::format("{}: symbol '{}' is not a number, cannot map it to a name", source, symbol));
  auto it = mapping.find(v + offset);
  if (it == mapping.end())
    throw Error(fmt::format("{}: symbol '{}' (id {}) has no entry in the mapping", source, symbol, v + offset));
  return it->second;
}
}  // namespace

void rename_symbols(Corpus& corpus, const std::map<long, std::string>& mapping, long offset, const std::string& source) {
  for (std::string& s : corpus.symbols) s = mapped(s, mapping, offset, source);
}

void rename_symbols(AndOrGrammar& grammar, const std::map<long, std::string>& mapping, long offset,
                    const std::string& source) {
  for (GrammarNode& n : grammar.nodes)
    if (n.is_terminal()) n.name = mapped(n.name, mapping, offset, source);
}

}  // namespace pipeline::grammar
