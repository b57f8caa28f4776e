// A stage's table under several graph seeds, aggregated cell by cell: how much a result moves
// when the demonstrations, splits or trials are drawn again. The engine knows nothing of what a
// table means, only the core type (<pipe/types.h>): rows are matched across seeds by their text
// columns (method, bottle, outcome), and every numeric column gets its mean, sample standard
// deviation and range over the seeds that have the row. A table's own per-trial intervals
// (baxter.evaluate's ci_low, ci_high) are numeric columns like any other: the per-seed table
// keeps each seed's, and the aggregate shows their mean and spread beside the rate's.
#pragma once

#include <pipe/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct SeedTables {
  std::string name;             // "table1.table"
  std::vector<uint64_t> seeds;  // whose table was there, in the sweep's order
  // The text columns; "occurrence" (or "row" in a table without text columns) when a key is
  // repeated within a table; "seeds", how many seeds have the row; then per numeric column c:
  // c_mean, c_sd (n - 1 in the denominator; NaN for one value), c_min, c_max, over the seeds'
  // values that are numbers (NaN, such as a cell without a paper value, is left out).
  Table aggregate;
  Table per_seed;               // "seed" (as text), then every table's rows as they were, stacked in seed order
  std::vector<std::string> numeric;  // the numeric columns aggregated, in the tables' order
};

// Throws pipeline::Error naming `name`, the seeds and their columns when two tables differ in
// their columns' names: the rows of different tables cannot be matched. A column that is text in
// one table and numbers in another is taken as text (a table read back from the cache's CSV
// has numbers where a computed one had numerals).
SeedTables aggregate_over_seeds(const std::string& name, const std::vector<uint64_t>& seeds,
                                const std::vector<const Table*>& tables);

}  // namespace v0
}  // namespace pipeline
