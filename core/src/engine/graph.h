// A validated graph: every stage type resolved, parameters converted and defaulted, every
// input connected to a producer of the right type, nodes in a topological order. Building it
// collects all errors of the graph file before anything runs.
#pragma once

#include "diagnostics.h"
#include "host_registry.h"
#include "matrix.h"
#include "pipeline_file.h"

#include <pipe/stage.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct Edge {
  size_t node = 0;  // producer, an index into Graph::nodes
  size_t port = 0;  // its output port
};

struct Node {
  std::string id;
  Mark mark;
  const StageType* type = nullptr;
  std::unique_ptr<Stage> stage;            // null in a graph built to be checked
  nlohmann::json params;                   // every parameter, defaults filled in
  std::vector<std::vector<Edge>> inputs;   // per input port of the spec, its producers
  uint64_t seed = 0;                       // derived from the graph seed and the id
  std::optional<uint64_t> graph_seed;      // the seed in place of the graph's, from a matrix over seed:
  StageLimits limits;                      // none unless the graph file gives them
};

// One output of one stage under several graph seeds, its tables to be aggregated over them
// (seed_tables.h): the copies of a stage in a seed sweep (seed_sweep.h), or the elements of a
// matrix over `seed:` that share their other axes' labels.
struct SeedTableSet {
  std::string name;            // "table1.table": the stage and port, the stem of its files under seeds/
  std::vector<uint64_t> seeds;  // in the order of the sweep or the matrix
  std::vector<Edge> sources;    // per seed, the node and its output port
};

struct Graph {
  std::string name;
  uint64_t seed = 0;
  std::vector<uint64_t> seeds;  // a seed sweep's graph seeds (seed_sweep.h); empty for one graph
  std::vector<std::string> files;
  std::vector<Node> nodes;  // topological order; ties keep declaration order
  std::vector<MatrixGroup> matrices;  // the matrix stages the nodes were expanded from
  std::vector<SeedTableSet> seed_tables;  // the tables aggregated over seeds after the run

  const Node* find(const std::string& id) const;
  // The fully resolved configuration, as written into run.json.
  nlohmann::json resolved() const;
};

// What a graph is built for: to run it, with a stage instance in every node, or to check it
// (`validate`, `graph`), where the nodes' types come from HostRegistry::stage_spec, no stage is
// made and no plugin is loaded. Both report the same problems.
enum class GraphPurpose { Run, Check };

// Throws ConfigError with every problem found.
Graph build_graph(const PipelineDecl& pipeline, const HostRegistry& registry, GraphPurpose purpose = GraphPurpose::Run);

// The seed a stage gets from the graph seed and its id.
uint64_t stage_seed(uint64_t graph_seed, const std::string& stage_id);

}  // namespace v0
}  // namespace pipeline
