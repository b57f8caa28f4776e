#include "seed_sweep.h"

#include <pipe/error.h>
#include <pipe/types.h>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <string_view>

namespace pipeline {
inline namespace v0 {
namespace {

constexpr const char* kSeedsSyntax = "write seeds as 1..10, 1,4,7 or 1..3,10";

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

// Whether any other node reads an output of each node: the ones none reads end the graph.
std::vector<bool> read_by_another(const Graph& graph) {
  std::vector<bool> read(graph.nodes.size(), false);
  for (const Node& node : graph.nodes)
    for (const auto& port : node.inputs)
      for (const Edge& e : port) read[e.node] = true;
  return read;
}

// The Table outputs of a node, as port indices.
std::vector<size_t> table_ports(const Node& node) {
  std::vector<size_t> out;
  for (size_t o = 0; o < node.type->spec.outputs.size(); ++o)
    if (node.type->spec.outputs[o].type == Table::kTypeName) out.push_back(o);
  return out;
}

}  // namespace

std::vector<uint64_t> parse_seeds(const std::string& text) {
  auto fail = [&](const std::string& why) { throw Error(fmt::format("--seeds '{}': {}", text, why)); };
  auto number = [&](std::string_view part) {
    part = trimmed(part);
    uint64_t value = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size())
      fail(fmt::format("'{}' is not a non-negative integer below 2^64 ({})", part, kSeedsSyntax));
    return value;
  };
  std::vector<uint64_t> seeds;
  std::set<uint64_t> seen;
  auto add = [&](uint64_t seed) {
    if (!seen.insert(seed).second) fail(fmt::format("seed {} is given twice", seed));
    if (seeds.size() == kMaxSweepSeeds) fail(fmt::format("more than {} seeds", kMaxSweepSeeds));
    seeds.push_back(seed);
  };
  if (trimmed(text).empty()) fail(fmt::format("no seeds ({})", kSeedsSyntax));
  std::string_view rest = text;
  for (;;) {
    const size_t comma = rest.find(',');
    const std::string_view item = trimmed(rest.substr(0, comma));
    if (item.empty()) fail(fmt::format("an empty item between commas ({})", kSeedsSyntax));
    if (const size_t dots = item.find(".."); dots == std::string_view::npos) {
      add(number(item));
    } else {
      const uint64_t first = number(item.substr(0, dots)), last = number(item.substr(dots + 2));
      if (last < first) fail(fmt::format("the range '{}' runs backwards (write {}..{})", item, last, first));
      if (last - first >= kMaxSweepSeeds) fail(fmt::format("the range '{}' has more than {} seeds", item, kMaxSweepSeeds));
      for (uint64_t s = first;; ++s) {
        add(s);
        if (s == last) break;
      }
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return seeds;
}

std::string seed_prefix(uint64_t seed) { return fmt::format("seed{}", seed); }

Graph sweep_graph(std::vector<Graph> per_seed, const std::vector<uint64_t>& seeds) {
  if (per_seed.empty() || per_seed.size() != seeds.size())
    throw Error(fmt::format("a seed sweep needs one graph per seed: {} graphs for {} seeds", per_seed.size(), seeds.size()));
  Graph out;
  out.name = per_seed.front().name;
  out.seed = per_seed.front().seed;
  out.seeds = seeds;
  out.files = per_seed.front().files;
  // The evaluation: Table outputs of the stages no other stage reads, the same in every copy.
  const std::vector<bool> read = read_by_another(per_seed.front());
  const size_t n = per_seed.front().nodes.size();
  for (size_t i = 0; i < n; ++i) {
    if (read[i]) continue;
    for (size_t o : table_ports(per_seed.front().nodes[i])) {
      SeedTableSet set{per_seed.front().nodes[i].id + "." + per_seed.front().nodes[i].type->spec.outputs[o].name, seeds, {}};
      for (size_t k = 0; k < seeds.size(); ++k) set.sources.push_back(Edge{k * n + i, o});
      out.seed_tables.push_back(std::move(set));
    }
  }
  for (size_t k = 0; k < seeds.size(); ++k) {
    Graph& g = per_seed[k];
    if (g.nodes.size() != n) throw Error("the graphs of a seed sweep differ in their stages");
    const std::string prefix = seed_prefix(seeds[k]) + "/";
    for (Node& node : g.nodes) {
      node.id = prefix + node.id;
      if (!node.graph_seed) node.graph_seed = seeds[k];  // a matrix over seed: keeps its own
      for (auto& port : node.inputs)
        for (Edge& e : port) e.node += k * n;
      out.nodes.push_back(std::move(node));
    }
    for (MatrixGroup& m : g.matrices) {
      m.stage = prefix + m.stage;
      for (std::string& id : m.ids) id = prefix + id;
      out.matrices.push_back(std::move(m));
    }
  }
  return out;
}

Graph build_sweep(PipelineDecl pipeline, const HostRegistry& registry, GraphPurpose purpose, const std::vector<uint64_t>& seeds) {
  std::vector<Graph> copies;
  for (uint64_t seed : seeds) {
    pipeline.seed = seed;
    copies.push_back(build_graph(pipeline, registry, purpose));
  }
  return sweep_graph(std::move(copies), seeds);
}

std::vector<SeedTableSet> matrix_seed_tables(const Graph& graph) {
  std::vector<SeedTableSet> out;
  const std::vector<bool> read = read_by_another(graph);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < graph.nodes.size(); ++i) index.emplace(graph.nodes[i].id, i);
  for (const MatrixGroup& m : graph.matrices) {
    const auto seed_axis = std::find(m.axes.begin(), m.axes.end(), "seed");
    if (seed_axis == m.axes.end()) continue;
    const size_t s = static_cast<size_t>(seed_axis - m.axes.begin());
    // The elements by the labels of the other axes, in matrix order (the last axis turns fastest).
    std::vector<std::pair<std::string, std::vector<size_t>>> by_rest;
    for (size_t e = 0; e < m.ids.size(); ++e) {
      std::vector<std::string> rest;
      for (size_t a = m.axes.size(), left = e; a-- > 0; left /= m.labels[a].size())
        if (a != s) rest.insert(rest.begin(), m.labels[a][left % m.labels[a].size()]);
      const std::string key = fmt::format("{}", fmt::join(rest, "_"));
      auto it = std::find_if(by_rest.begin(), by_rest.end(), [&](const auto& p) { return p.first == key; });
      if (it == by_rest.end()) it = by_rest.insert(by_rest.end(), {key, {}});
      const auto node = index.find(m.ids[e]);
      if (node != index.end()) it->second.push_back(node->second);
    }
    for (const auto& [key, nodes] : by_rest) {
      if (nodes.size() < 2 || std::any_of(nodes.begin(), nodes.end(), [&](size_t i) { return read[i] || !graph.nodes[i].graph_seed; }))
        continue;
      for (size_t o : table_ports(graph.nodes[nodes.front()])) {
        SeedTableSet set{fmt::format("{}{}{}.{}", m.stage, key.empty() ? "" : "_", key, graph.nodes[nodes.front()].type->spec.outputs[o].name),
                         {}, {}};
        for (size_t i : nodes) set.seeds.push_back(*graph.nodes[i].graph_seed), set.sources.push_back(Edge{i, o});
        out.push_back(std::move(set));
      }
    }
  }
  return out;
}

}  // namespace v0
}  // namespace pipeline
