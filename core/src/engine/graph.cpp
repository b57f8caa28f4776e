#include "graph.h"

#include "isolated_stage.h"
#include "seed_sweep.h"

#include <fmt/format.h>
#include <xxhash.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

namespace pipeline {
inline namespace v0 {

uint64_t stage_seed(uint64_t graph_seed, const std::string& stage_id) {
  return XXH3_64bits_withSeed(stage_id.data(), stage_id.size(), graph_seed);
}

const Node* Graph::find(const std::string& id) const {
  for (const auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

nlohmann::json Graph::resolved() const {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& n : nodes) {
    nlohmann::json in = nlohmann::json::object();
    const auto& spec = n.type->spec;
    for (size_t p = 0; p < n.inputs.size(); ++p) {
      if (n.inputs[p].empty()) continue;
      nlohmann::json refs = nlohmann::json::array();
      for (const Edge& e : n.inputs[p]) refs.push_back(nodes[e.node].id + "." + nodes[e.node].type->spec.outputs[e.port].name);
      in[spec.inputs[p].name] = spec.inputs[p].multiple ? refs : refs[0];
    }
    stages[n.id] = {{"use", spec.name}, {"plugin", n.type->plugin}, {"version", n.type->version}, {"with", n.params}, {"in", in}};
    if (n.limits.seconds) stages[n.id]["limits"]["time"] = n.limits.time_text;
    if (n.limits.bytes) stages[n.id]["limits"]["memory"] = n.limits.memory_text;
    if (n.graph_seed) stages[n.id]["graph_seed"] = *n.graph_seed;
  }
  nlohmann::json out = {{"pipeline", name}, {"seed", seed}, {"files", files}, {"stages", stages}};
  // A sweep's copies take their seeds from here; the file's own seed is then unused.
  if (!seeds.empty()) out.erase("seed"), out["seeds"] = seeds;
  // Which stages a matrix stage became; absent without one, so such a record reads as before.
  for (const auto& m : matrices) {
    nlohmann::json axes = nlohmann::json::object();
    for (size_t a = 0; a < m.axes.size(); ++a) axes[m.axes[a]] = m.labels[a];
    out["matrices"][m.stage] = {{"summary", m.str()}, {"axes", axes}, {"ids", m.ids}};
  }
  return out;
}

namespace {

// Orders nodes so every producer precedes its consumers; reports cycles stage by stage.
std::vector<size_t> topological_order(const std::vector<Node>& nodes, const std::vector<Mark>& marks, Diagnostics& d) {
  const size_t n = nodes.size();
  std::vector<std::set<size_t>> consumers(n);
  std::vector<size_t> indegree(n, 0);
  for (size_t i = 0; i < n; ++i) {
    std::set<size_t> producers;
    for (const auto& port : nodes[i].inputs)
      for (const Edge& e : port) producers.insert(e.node);
    for (size_t p : producers) consumers[p].insert(i), ++indegree[i];
  }
  std::vector<size_t> order;
  std::set<size_t> ready;
  for (size_t i = 0; i < n; ++i)
    if (indegree[i] == 0) ready.insert(i);
  while (!ready.empty()) {
    size_t i = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(i);
    for (size_t c : consumers[i])
      if (--indegree[c] == 0) ready.insert(c);
  }
  if (order.size() == n) return order;
  // Walk producers from a stuck node until one repeats: that is a cycle.
  size_t start = 0;
  while (indegree[start] == 0) ++start;
  std::vector<size_t> path;
  std::map<size_t, size_t> position;
  size_t current = start;
  while (!position.count(current)) {
    position[current] = path.size();
    path.push_back(current);
    size_t next = current;
    for (const auto& port : nodes[current].inputs)
      for (const Edge& e : port)
        if (indegree[e.node] > 0) next = e.node;
    current = next;
  }
  std::vector<std::string> cycle;
  for (size_t k = position[current]; k < path.size(); ++k) cycle.push_back(nodes[path[k]].id);
  std::reverse(cycle.begin(), cycle.end());
  cycle.push_back(cycle.front());
  d.error(marks[current], fmt::format("the graph has a cycle: {}", fmt::join(cycle, " -> ")));
  return {};
}

}  // namespace

Graph build_graph(const PipelineDecl& declared, const HostRegistry& registry, GraphPurpose purpose) {
  Diagnostics d;
  Graph g;
  g.name = declared.name;
  g.seed = declared.seed;
  g.files = declared.files;

  auto type_of = [&](const std::string& use) { return purpose == GraphPurpose::Run ? registry.stage(use) : registry.stage_spec(use); };
  ExpandedPipeline expanded = expand_matrices(
      declared,
      [&](const std::string& use) -> const StageSpec* {
        const StageType* t = type_of(use);
        return t ? &t->spec : nullptr;
      },
      d);
  const PipelineDecl& pipeline = expanded.pipeline;
  g.matrices = std::move(expanded.groups);

  std::map<std::string, size_t> index;
  for (size_t i = 0; i < pipeline.stages.size(); ++i) index.emplace(pipeline.stages[i].id, i);
  std::vector<std::string> ids;
  for (const auto& s : pipeline.stages) ids.push_back(s.id);
  std::vector<Node> nodes(pipeline.stages.size());
  std::vector<Mark> marks;
  for (size_t i = 0; i < pipeline.stages.size(); ++i) {
    const StageDecl& s = pipeline.stages[i];
    Node& node = nodes[i];
    node.id = s.id;
    node.mark = s.mark;
    node.seed = stage_seed(s.seed.value_or(g.seed), s.id);
    if (s.seed) node.graph_seed = s.seed;
    marks.push_back(s.mark);
    node.type = type_of(s.use);
    if (!node.type) {
      if (!s.use.empty())
        d.error(s.use_mark, fmt::format("unknown stage type '{}'{}", s.use, did_you_mean(s.use, registry.stage_names())));
      continue;
    }
    const StageSpec& spec = node.type->spec;
    node.params = resolve_params(spec, s.with, s.mark, d);
    node.inputs.resize(spec.inputs.size());
    std::vector<std::string> port_names;
    for (const auto& p : spec.inputs) port_names.push_back(p.name);
    for (const auto& [port, refs] : s.in) {
      const Mark& pm = s.in_marks.at(port);
      const PortSpec* in = spec.input(port);
      if (!in) {
        d.error(pm, fmt::format("stage type '{}' has no input '{}'{}", spec.name, port, did_you_mean(port, port_names)));
        continue;
      }
      if (refs.size() > 1 && !in->multiple)
        d.error(pm, fmt::format("input '{}' of '{}' takes one value, {} are given", port, spec.name, refs.size()));
      const size_t port_index = static_cast<size_t>(in - spec.inputs.data());
      for (const InputRef& ref : refs) {
        auto producer = index.find(ref.stage);
        if (producer == index.end()) {
          d.error(ref.mark, fmt::format("input '{}' refers to unknown stage '{}'{}", port, ref.stage, did_you_mean(ref.stage, ids)));
          continue;
        }
        const StageDecl& ps = pipeline.stages[producer->second];
        const StageType* ptype = type_of(ps.use);
        if (!ptype) continue;  // already reported
        const PortSpec* out = ptype->spec.output(ref.port);
        if (!out) {
          std::vector<std::string> outs;
          for (const auto& o : ptype->spec.outputs) outs.push_back(o.name);
          d.error(ref.mark, fmt::format("stage '{}' ({}) has no output '{}'{}; it has: {}", ref.stage, ps.use, ref.port,
                                        did_you_mean(ref.port, outs), fmt::join(outs, ", ")));
          continue;
        }
        if (out->type != in->type && in->type != Value::kTypeName) {
          d.error(ref.mark, fmt::format("type mismatch: {}.{} is a {}, but input '{}' of '{}' takes a {}", ref.stage, ref.port,
                                        out->type, port, s.id, in->type));
          continue;
        }
        node.inputs[port_index].push_back(Edge{producer->second, static_cast<size_t>(out - ptype->spec.outputs.data())});
      }
    }
    for (size_t p = 0; p < spec.inputs.size(); ++p) {
      const PortSpec& in = spec.inputs[p];
      if (in.required && node.inputs[p].empty() && !s.in.count(in.name))
        d.error(s.mark, fmt::format("stage '{}' ({}) is missing required input '{}' ({}, {})", s.id, spec.name, in.name, in.type, in.doc));
      if (in.type != Value::kTypeName && !registry.value_type_facts(in.type).known)
        d.error(s.use_mark, fmt::format("input '{}' of '{}' takes type '{}', which no plugin registers", in.name, spec.name, in.type));
    }
    for (const auto& out : spec.outputs)
      if (!registry.value_type_facts(out.type).known)
        d.error(s.use_mark, fmt::format("output '{}' of '{}' has type '{}', which no plugin registers", out.name, spec.name, out.type));
    // A stage with limits runs in a process of its own and hands its outputs back through files.
    node.limits = s.limits;
    if (s.limits.any())
      if (const std::string problem = limits_problem(spec, registry); !problem.empty())
        d.error(s.limits_mark, fmt::format("stage '{}' cannot take limits: it runs in a process of its own under them and its "
                                           "outputs come back through their codecs, but {}",
                                           s.id, problem));
    if (purpose == GraphPurpose::Run) node.stage = node.type->factory();
  }
  if (d.empty()) {
    std::vector<size_t> order = topological_order(nodes, marks, d);
    if (d.empty()) {
      // Renumber edges into the new order.
      std::vector<size_t> new_index(nodes.size());
      for (size_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
      for (auto& node : nodes)
        for (auto& port : node.inputs)
          for (auto& e : port) e.node = new_index[e.node];
      for (size_t k : order) g.nodes.push_back(std::move(nodes[k]));
      g.seed_tables = matrix_seed_tables(g);
    }
  }
  if (!d.empty()) throw ConfigError(std::move(d));
  return g;
}

}  // namespace v0
}  // namespace pipeline
