// Running a validated graph: topological scheduling on a thread pool, the cache, the run
// directory (run.json, report.html, log, outputs, artifacts), cancellation and failure handling.
#pragma once

#include "graph.h"
#include "host_registry.h"
#include "seed_tables.h"

#include <nlohmann/json.hpp>
#include <spdlog/common.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct RunOptions {
  unsigned jobs = 0;                     // 0: the number of cores
  bool use_cache = true;
  std::set<std::string> rerun;           // stage ids to run even when cached
  bool explain = false;                  // log why each stage was or was not taken from the cache
  std::filesystem::path cache_dir = ".pipe/cache";
  std::filesystem::path out_dir;         // empty: runs/<pipeline>/<timestamp>
  std::filesystem::path runs_root = "runs";
  bool save_outputs = true;              // write every output into the run directory
  const std::atomic<bool>* cancel = nullptr;
  spdlog::level::level_enum level = spdlog::level::info;
  bool console = true;                   // log to the terminal (and draw progress)
  bool interactive = false;              // the terminal is a TTY: progress bars instead of lines
  nlohmann::json plugins = nlohmann::json::array();  // recorded in run.json
  std::string command_line;              // recorded in run.json and the report
};

enum class StageStatus { NotRun, Ran, Cached, Failed, Cancelled };
const char* to_string(StageStatus status);

struct StageReport {
  std::string id;
  std::string use;
  StageStatus status = StageStatus::NotRun;
  double seconds = 0;
  std::string error;
  std::vector<std::string> warnings;
  std::string key;
  std::string explanation;  // why it was or was not taken from the cache
};

struct RunReport {
  int exit_code = 0;  // 0 success, 1 a stage failed, 130 cancelled
  std::filesystem::path run_dir;
  std::filesystem::path report;                // report.html; empty if it could not be written
  std::vector<StageReport> stages;             // in graph order
  std::vector<std::vector<ValuePtr>> outputs;  // per node, per output port (empty if not produced)
  std::vector<std::vector<std::string>> hashes;
  double seconds = 0;
  // Graph::seed_tables aggregated, each also written as seeds/<name>.csv and .per-seed.csv; a
  // set whose tables cannot be matched is an error here and fails the run.
  std::vector<SeedTables> seed_tables;
  std::vector<std::string> seed_table_errors;
};

// Throws pipeline::Error when `dir` exists and is not an empty directory: a run never writes
// into an earlier run's directory.
void require_fresh_run_dir(const std::filesystem::path& dir);

RunReport run_graph(const Graph& graph, const HostRegistry& registry, const RunOptions& options);

// The end-of-run table: stage, status, time, cached.
std::string summary_table(const RunReport& report);

}  // namespace v0
}  // namespace pipeline
