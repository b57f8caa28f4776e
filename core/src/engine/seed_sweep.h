// Seed sweeps: `pipe run FILE --seeds 1..10` runs the whole graph once per graph seed, as one
// graph the engine schedules together. The copy for seed S is the graph built from the file with
// `seed: S`, its nodes renamed `seed<S>/<id>`: a node's seed is still stage_seed(S, id) of its
// own id, so its cache key (which holds the seed, never the id) is the one a run of the file
// with `seed: S` gives it, and the two runs share their cache entries. The run directory then
// holds outputs/seed<S>/<stage>/ and artifacts/seed<S>/<stage>/.
#pragma once

#include "graph.h"

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

// More graph copies than this are refused: each is a whole graph in memory.
constexpr size_t kMaxSweepSeeds = 1000;

// "1..10", "1,4,7" or a mix ("1..3,10"): the seeds in the order written. Throws pipeline::Error
// quoting the text and the part at fault (not a non-negative integer, an empty part, a range
// that runs backwards, a seed given twice, more than kMaxSweepSeeds).
std::vector<uint64_t> parse_seeds(const std::string& text);

// "seed7": the folder and id prefix of the copy for graph seed 7.
std::string seed_prefix(uint64_t seed);

// The graphs per_seed[k], each built from the same file with its seed set to seeds[k], as one
// graph of copies in that order; Graph::seed_tables lists the Table outputs of the stages no
// other stage reads (the evaluation), to be aggregated over the seeds (seed_tables.h).
Graph sweep_graph(std::vector<Graph> per_seed, const std::vector<uint64_t>& seeds);

// `pipeline` built once per seed in place of its `seed:`, as one graph (sweep_graph): what
// `pipe run --seeds` runs. Throws ConfigError as build_graph does, at the first seed, so that
// each error of the file is reported once.
Graph build_sweep(PipelineDecl pipeline, const HostRegistry& registry, GraphPurpose purpose, const std::vector<uint64_t>& seeds);

// The sets a matrix over `seed:` makes: for every combination of the matrix's other axes, the
// Table outputs of its elements when no other stage reads them. A matrix whose elements feed one
// tables stage (a list input takes them all) pools their trials into one table: there is nothing
// per seed to aggregate, and no set; a sweep (--seeds) gives an evaluation per seed.
std::vector<SeedTableSet> matrix_seed_tables(const Graph& graph);

}  // namespace v0
}  // namespace pipeline
