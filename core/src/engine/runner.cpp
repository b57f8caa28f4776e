#include "runner.h"

#include "build_id.h"
#include "cache.h"
#include "confined_path.h"
#include "execute.h"
#include "file_copy.h"
#include "hash.h"
#include "isolated_stage.h"
#include "report.h"
#include "value_files.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/plot.h>
#include <pipe/vocab/register.h>

#include <fmt/format.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/basic_file_sink.h>

#include <dlfcn.h>

#include <chrono>
#include <condition_variable>
#include <ctime>
#include <map>
#include <mutex>
#include <thread>

namespace pipeline {
inline namespace v0 {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* to_string(StageStatus status) {
  switch (status) {
    case StageStatus::NotRun: return "not run";
    case StageStatus::Ran: return "ran";
    case StageStatus::Cached: return "cached";
    case StageStatus::Failed: return "FAILED";
    case StageStatus::Cancelled: return "cancelled";
  }
  return "?";
}

namespace {

// What a plugin's results are keyed on: its build ID, else its bytes; the SDK's version for a
// stage type without a file (the host's own).
std::string plugin_build(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) return PIPE_VERSION;
  const std::string id = elf_build_id(file);
  return id.empty() ? hash_path(file) : "build-id " + id;
}

// The build of the shared libraries every plugin calls into (the SDK, with its plots and page
// writers, and the vocabulary's codecs): a plugin that was not rebuilt still makes other
// results when they change, so they are part of every key.
std::string shared_libraries_build() {
  std::string out;
  for (const void* symbol : {reinterpret_cast<const void*>(&plot::palette), reinterpret_cast<const void*>(&vocab::register_all)}) {
    Dl_info info{};
    if (dladdr(symbol, &info) == 0 || !info.dli_fname) continue;
    out += std::filesystem::path(info.dli_fname).filename().string() + " " + plugin_build(info.dli_fname) + "; ";
  }
  return out;
}

// The local time now, in a strftime format.
std::string timestamp(const char* format = "%Y%m%d-%H%M%S") {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, format, &tm);
  return buffer;
}

// A run directory holds one run: a --out that names a directory with anything in it is refused,
// and two runs started in the same second get runs/<pipeline>/<timestamp>-2, -3, ...
fs::path make_run_dir(const Graph& graph, const RunOptions& options) {
  std::error_code ec;
  if (!options.out_dir.empty()) {
    require_fresh_run_dir(options.out_dir);
    fs::create_directories(options.out_dir, ec);
    if (ec) throw Error(fmt::format("cannot create the run directory {}: {}", options.out_dir.string(), ec.message()));
    return options.out_dir;
  }
  const fs::path base = confined_path(options.runs_root, fs::path(graph.name) / timestamp());
  fs::create_directories(base.parent_path(), ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", base.parent_path().string(), ec.message()));
  for (int n = 1; n < 10000; ++n) {
    const fs::path dir = n == 1 ? base : fs::path(base.string() + "-" + std::to_string(n));
    // create_directory is false when the name is taken, by this or any other process.
    if (fs::create_directory(dir, ec)) return dir;
    if (ec) throw Error(fmt::format("cannot create the run directory {}: {}", dir.string(), ec.message()));
  }
  throw Error(fmt::format("cannot create a run directory: {}-2 to -9999 all exist", base.string()));
}

// Path parameters enter the key by the content they name, so editing a recording reruns.
nlohmann::json params_for_key(const StageSpec& spec, const nlohmann::json& params) {
  nlohmann::json out = params;
  auto content = [](const nlohmann::json& p) -> nlohmann::json {
    const std::string path = p.get<std::string>();
    if (path.empty()) return p;
    std::error_code ec;
    if (!fs::exists(path, ec)) return {{"path", path}, {"content", "missing"}};
    return {{"path", path}, {"content", hash_path(path)}};
  };
  for (const auto& p : spec.params) {
    if (p.type == ParamType::Path) out[p.name] = content(params.at(p.name));
    if (p.type == ParamType::List && p.element == ParamType::Path)
      for (auto& item : out[p.name]) item = content(item);
  }
  return out;
}

bool cacheable(const StageSpec& spec, const HostRegistry& registry) {
  for (const auto& out : spec.outputs) {
    const ValueType* t = registry.value_type(out.type);
    if (!t || !t->info.codec) return false;
  }
  return true;
}

// The tables of Graph::seed_tables over the seeds whose stage produced one (a failed or
// cancelled seed is left out, and the seeds named say so), written under seeds/.
void aggregate_seed_tables(const Graph& graph, RunReport& report, spdlog::logger& log) {
  for (const SeedTableSet& set : graph.seed_tables) {
    std::vector<uint64_t> seeds;
    std::vector<const Table*> tables;
    for (size_t k = 0; k < set.sources.size(); ++k) {
      const auto& outputs = report.outputs[set.sources[k].node];
      if (set.sources[k].port >= outputs.size() || !outputs[set.sources[k].port]) continue;
      const auto* table = dynamic_cast<const Table*>(outputs[set.sources[k].port].get());
      if (!table) continue;
      seeds.push_back(set.seeds[k]);
      tables.push_back(table);
    }
    if (tables.empty()) continue;
    try {
      SeedTables t = aggregate_over_seeds(set.name, seeds, tables);
      if (t.per_seed.rows() == 0) continue;  // no seed's table has a row (baxter.evaluate's episodes without online learning)
      io::write_csv(lexically_confined_path(report.run_dir / "seeds", set.name + ".csv"), t.aggregate);
      io::write_csv(lexically_confined_path(report.run_dir / "seeds", set.name + ".per-seed.csv"), t.per_seed);
      log.info("{}: aggregated over {} seeds into seeds/{}.csv", set.name, seeds.size(), set.name);
      report.seed_tables.push_back(std::move(t));
    } catch (const std::exception& e) {
      log.error("{}", e.what());
      report.seed_table_errors.push_back(e.what());
    }
  }
}

}  // namespace

void require_fresh_run_dir(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw Error(fmt::format("--out {}: exists and is not a directory", dir.string()));
  if (!fs::is_empty(dir, ec))
    throw Error(fmt::format("--out {}: the directory is not empty; a run never writes into an earlier run's directory "
                            "(name a new one, or omit --out for runs/<pipeline>/<timestamp>)",
                            dir.string()));
}

RunReport run_graph(const Graph& graph, const HostRegistry& registry, const RunOptions& options) {
  const auto started = Clock::now();
  const std::string started_at = timestamp("%Y-%m-%d %H:%M:%S %z");
  const unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  RunReport report;
  report.run_dir = make_run_dir(graph, options);
  // Everything written into the run directory is built here and renamed into place.
  const fs::path scratch = report.run_dir / ".tmp";
  const size_t n = graph.nodes.size();
  report.stages.resize(n);
  report.outputs.resize(n);
  report.hashes.resize(n);
  for (size_t i = 0; i < n; ++i) report.stages[i].id = graph.nodes[i].id, report.stages[i].use = graph.nodes[i].type->spec.name;

  // run.json says what the run is doing from its start: "running" until it ends "completed",
  // "failed" or "interrupted" (Ctrl-C, SIGTERM). One still saying "running" with no pipe process
  // alive was killed outright (kill -9, power loss).
  // Built once: the configuration of a large graph is most of the record.
  nlohmann::json record = {{"pipeline", graph.name},
                           {"pipe_version", PIPE_VERSION},
                           {"command", options.command_line},
                           {"started", started_at},
                           {"jobs", jobs},
                           {"cache", options.use_cache ? fs::absolute(options.cache_dir).string() : "disabled"},
                           {"plugins", options.plugins},
                           {"config", graph.resolved()}};
  auto write_record = [&](const char* status) {
    nlohmann::json stages = nlohmann::json::array();
    for (size_t i = 0; i < n; ++i) {
      const auto& s = report.stages[i];
      nlohmann::json j = {{"id", s.id},     {"use", s.use},         {"status", to_string(s.status)},
                          {"seconds", s.seconds}, {"cached", s.status == StageStatus::Cached}, {"key", s.key},
                          {"warnings", s.warnings}};
      if (!s.error.empty()) j["error"] = s.error;
      if (!s.explanation.empty()) j["explanation"] = s.explanation;
      stages.push_back(std::move(j));
    }
    record["status"] = status;
    record["exit_status"] = report.exit_code;
    record["seconds"] = report.seconds;
    record["stages"] = std::move(stages);
    io::write_json(report.run_dir / "run.json", record);
  };
  write_record("running");

  auto board = std::make_shared<ProgressBoard>(options.interactive, std::chrono::seconds(10));
  std::vector<spdlog::sink_ptr> sinks;
  auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((report.run_dir / "log.txt").string(), true);
  file_sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
  sinks.push_back(file_sink);
  if (options.console) {
    auto console = std::make_shared<ConsoleSink>(board);
    console->set_pattern("[%n] %^%l%$: %v");
    sinks.push_back(console);
  }
  spdlog::logger log("pipe", sinks.begin(), sinks.end());
  log.set_level(options.level);

  Cache cache(options.cache_dir);
  // A rebuilt plugin keeps its version but not its behaviour: its results are keyed on its build
  // (the linker's build ID, which an install's RPATH edit leaves alone), else on its bytes.
  std::map<std::string, std::string> plugin_builds;
  if (options.use_cache)
    for (const Node& node : graph.nodes)
      if (!plugin_builds.count(node.type->file)) plugin_builds[node.type->file] = plugin_build(node.type->file);
  const std::string libraries = options.use_cache ? shared_libraries_build() : "";
  const unsigned stage_threads = std::max(1u, jobs);

  // A stage's outputs saved into the run directory from its cache entry: copies of the entry's
  // files, except a Path the entry stores relative to the artifacts, written anew to name this
  // run's copy of them.
  auto save_outputs_of = [&](const CachedOutputs& entry, const StageSpec& spec, const fs::path& outputs_dir) {
    for (size_t o = 0; o < spec.outputs.size(); ++o) {
      const auto* t = registry.value_type(entry.values[o]->type_name());
      const std::string file = payload_name(spec.outputs[o].name, *t->info.codec);
      if (entry.relocated[o]) {
        write_value(*entry.values[o], *t, outputs_dir / file, scratch);
        continue;
      }
      clone(entry.entry / file, outputs_dir / file, scratch);
      clone(entry.entry / (file + ".meta.json"), outputs_dir / (file + ".meta.json"), scratch);
    }
  };

  // Runs node i on a worker; everything it touches besides its own report slot is read-only
  // until it signals completion under `mutex`.
  auto run_node = [&](size_t i) {
    const Node& node = graph.nodes[i];
    const StageSpec& spec = node.type->spec;
    StageReport& r = report.stages[i];
    const auto t0 = Clock::now();
    try {
      StageInvocation inv;
      inv.stage = node.stage.get();
      inv.id = node.id;
      inv.params = &node.params;
      inv.seed = node.seed;
      inv.threads = stage_threads;
      inv.sinks = sinks;
      inv.level = options.level;
      // The run directory is new and this run's alone (make_run_dir): below it, names need only
      // the lexical check.
      inv.artifacts = lexically_confined_path(report.run_dir / "artifacts", node.id);
      const fs::path outputs_dir = lexically_confined_path(report.run_dir / "outputs", node.id);
      inv.cancel = options.cancel;
      inv.progress = board.get();
      inv.inputs.resize(spec.inputs.size());
      for (size_t p = 0; p < spec.inputs.size(); ++p)
        for (const Edge& e : node.inputs[p]) inv.inputs[p].push_back(report.outputs[e.node][e.port]);

      const bool can_cache = options.use_cache && cacheable(spec, registry);
      nlohmann::json components;
      if (options.use_cache) {
        nlohmann::json input_hashes = nlohmann::json::object();
        for (size_t p = 0; p < spec.inputs.size(); ++p)
          for (const Edge& e : node.inputs[p]) input_hashes[spec.inputs[p].name].push_back(report.hashes[e.node][e.port]);
        nlohmann::json codecs = nlohmann::json::object();
        for (const auto& out : spec.outputs) {
          const auto* t = registry.value_type(out.type);
          codecs[out.name] = fmt::format("{}@{}", out.type, t && t->info.codec ? t->info.codec->version : 0);
        }
        components = {{"stage", spec.name},   {"plugin", node.type->plugin}, {"version", node.type->version},
                      {"build", plugin_builds.at(node.type->file)}, {"libraries", libraries},
                      {"params", params_for_key(spec, node.params)}, {"inputs", input_hashes}, {"seed", node.seed},
                      {"outputs", codecs}};
        r.key = Cache::key_of(components);
        if (options.explain) {
          auto before = cache.previous(graph.name, node.id);
          r.explanation = before ? explain_difference(before->at("components"), components) : "first run of this stage";
        }
      }

      if (can_cache && !options.rerun.count(node.id)) {
        std::string why;
        if (auto hit = cache.load(r.key, spec, registry, inv.artifacts, why)) {
          if (fs::exists(hit->artifacts)) clone_tree(hit->artifacts, inv.artifacts, scratch);
          if (options.save_outputs) save_outputs_of(*hit, spec, outputs_dir);
          report.outputs[i] = std::move(hit->values);
          report.hashes[i] = std::move(hit->hashes);
          r.status = StageStatus::Cached;
          r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
          cache.remember(graph.name, node.id, r.key, components);
          log.info("{}: cached ({})", node.id, options.explain ? r.explanation : "unchanged");
          return;
        }
        if (why != "no cache entry") log.warn("{}: {}", node.id, why);
        if (options.explain) r.explanation += why == "no cache entry" ? "" : "; " + why;
      } else if (options.explain) {
        r.explanation = !options.use_cache ? "cache disabled (--no-cache)"
                        : options.rerun.count(node.id) ? "--rerun " + node.id
                                                       : "outputs of an in-memory type are never cached";
      }

      board->start(node.id);
      log.info("{}: running {}{}", node.id, spec.name, options.explain && !r.explanation.empty() ? " (" + r.explanation + ")" : "");
      StageOutcome outcome;
      try {
        outcome = node.limits.any() ? execute_isolated(inv, node.limits, registry, lexically_confined_path(scratch / "isolated", node.id))
                                    : execute_stage(inv);
      } catch (...) {
        board->finish(node.id);
        throw;
      }
      board->finish(node.id);
      r.warnings = std::move(outcome.warnings);
      // An interface's value is cached only when its implementation registers a codec.
      bool writable = true;
      for (const ValuePtr& v : outcome.outputs) writable = writable && registry.can_write(*v);
      if (can_cache && writable) {
        const CachedOutputs stored = cache.store(r.key, components, spec, outcome.outputs, registry, inv.artifacts);
        report.hashes[i] = stored.hashes;
        cache.remember(graph.name, node.id, r.key, components);
        // Copied from the entry rather than encoded a second time.
        if (options.save_outputs) save_outputs_of(stored, spec, outputs_dir);
      } else {
        // In-memory values are identified by what produced them.
        const std::string recipe = options.use_cache ? r.key : hash_hex(fmt::format("{}#{}", node.id, node.seed));
        for (const auto& out : spec.outputs) report.hashes[i].push_back(hash_hex(recipe + "." + out.name));
        if (options.save_outputs)
          for (size_t o = 0; o < spec.outputs.size(); ++o) {
            if (!registry.can_write(*outcome.outputs[o])) continue;
            const ValueType* t = registry.value_type(outcome.outputs[o]->type_name());
            write_value(*outcome.outputs[o], *t, outputs_dir / payload_name(spec.outputs[o].name, *t->info.codec), scratch);
          }
      }
      report.outputs[i] = std::move(outcome.outputs);
      r.status = StageStatus::Ran;
    } catch (const Cancelled&) {
      r.status = StageStatus::Cancelled;
      r.error = "cancelled";
    } catch (const std::exception& e) {
      r.status = StageStatus::Failed;
      r.error = e.what();
      log.error("stage '{}' ({}) failed: {}", node.id, node.type->spec.name, e.what());
    } catch (...) {
      // Not a std::exception (a plugin threw an int): still this stage's failure, never the process's.
      r.status = StageStatus::Failed;
      r.error = "threw an exception that is not a std::exception";
      log.error("stage '{}' ({}) failed: {}", node.id, node.type->spec.name, r.error);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  };

  // Scheduling: a node is ready when all its producers finished. Each worker takes the
  // lowest-numbered ready node, runs it, and releases its consumers itself, so no thread hand-off
  // sits between two stages. After a failure or Ctrl-C no new node starts, the running ones
  // finish, and the finished ones keep their outputs.
  std::vector<size_t> waiting(n, 0);
  std::vector<std::vector<size_t>> consumers(n);
  for (size_t i = 0; i < n; ++i) {
    std::set<size_t> producers;
    for (const auto& port : graph.nodes[i].inputs)
      for (const Edge& e : port) producers.insert(e.node);
    waiting[i] = producers.size();
    for (size_t p : producers) consumers[p].push_back(i);
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::set<size_t> ready;
  for (size_t i = 0; i < n; ++i)
    if (waiting[i] == 0) ready.insert(i);
  size_t running = 0;
  bool halted = false;
  auto halt = [&] { return halted || (options.cancel && options.cancel->load()); };
  auto all_done = [&] { return running == 0 && (ready.empty() || halt()); };
  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return all_done() || (!halt() && !ready.empty()); });
      if (all_done()) break;
      const size_t i = *ready.begin();
      ready.erase(ready.begin());
      ++running;
      lock.unlock();
      run_node(i);
      lock.lock();
      --running;
      const StageStatus s = report.stages[i].status;
      if (s == StageStatus::Failed || s == StageStatus::Cancelled) {
        if (!halted && running > 0) log.warn("stopping: waiting for {} running stage(s) to finish", running);
        halted = true;
      } else {
        for (size_t c : consumers[i])
          if (--waiting[c] == 0) ready.insert(c);
      }
      changed.notify_all();
    }
    changed.notify_all();
  };
  {
    std::vector<std::thread> workers;
    for (unsigned w = 1; w < std::min<size_t>(jobs, std::max<size_t>(n, 1)); ++w) workers.emplace_back(worker);
    worker();
    for (auto& t : workers) t.join();
  }

  bool failed = false, cancelled = options.cancel && options.cancel->load();
  for (auto& s : report.stages) {
    failed |= s.status == StageStatus::Failed;
    cancelled |= s.status == StageStatus::Cancelled;
    if (s.status == StageStatus::NotRun && cancelled) s.status = StageStatus::Cancelled;
  }
  aggregate_seed_tables(graph, report, log);
  failed |= !report.seed_table_errors.empty();
  report.exit_code = failed ? 1 : cancelled ? 130 : 0;
  if (!report.seed_tables.empty() || !report.seed_table_errors.empty()) {
    nlohmann::json sets = nlohmann::json::array();
    for (const SeedTables& t : report.seed_tables)
      sets.push_back({{"name", t.name}, {"seeds", t.seeds}, {"aggregate", "seeds/" + t.name + ".csv"},
                      {"per_seed", "seeds/" + t.name + ".per-seed.csv"}});
    record["seed_tables"] = std::move(sets);
    if (!report.seed_table_errors.empty()) record["seed_table_errors"] = report.seed_table_errors;
  }
  report.seconds = std::chrono::duration<double>(Clock::now() - started).count();

  write_record(report.exit_code == 0 ? "completed" : report.exit_code == 130 ? "interrupted" : "failed");
  std::error_code ec;
  fs::remove_all(scratch, ec);
  // The report is a view of the run: failing to write it is logged, never turned into a failed run.
  try {
    report.report = write_report(graph, report, record);
  } catch (const std::exception& e) {
    log.error("could not write {}: {}", (report.run_dir / "report.html").string(), e.what());
  }
  log.flush();
  return report;
}

std::string summary_table(const RunReport& report) {
  size_t width = 5;
  for (const auto& s : report.stages) width = std::max(width, s.id.size());
  std::string out = fmt::format("{:<{}}  {:<9}  {:>9}  {}\n", "stage", width, "status", "time", "cached");
  for (const auto& s : report.stages)
    out += fmt::format("{:<{}}  {:<9}  {:>8.3f}s  {}\n", s.id, width, to_string(s.status), s.seconds,
                       s.status == StageStatus::Cached ? "yes" : "no");
  return out;
}

}  // namespace v0
}  // namespace pipeline
