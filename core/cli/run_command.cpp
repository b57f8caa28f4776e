// `pipe run FILE` and `pipe validate FILE`.
#include "load_graph.h"
#include "session.h"

#include "engine/cache.h"
#include "engine/runner.h"
#include "engine/seed_sweep.h"

#include <pipe/error.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <unistd.h>

namespace pipeline {
inline namespace v0 {
namespace {

std::atomic<bool> g_cancel{false};

// Ctrl-C and SIGTERM (a job scheduler, `kill`) stop the run between stages, which then writes
// run.json saying "interrupted"; a second signal ends the process the usual way.
extern "C" void on_interrupt(int signal) {
  g_cancel.store(true);
  std::signal(signal, SIG_DFL);
}

struct RunArgs {
  std::string file;
  std::vector<std::string> overrides;
  unsigned jobs = 0;
  bool no_cache = false;
  std::vector<std::string> rerun;
  bool explain = false;
  std::string out;
  std::string cache_dir = ".pipe/cache";
  std::string seeds;  // "1..10", "1,4,7": a seed sweep (seed_sweep.h)
};

// The seeds of --seeds, or none without it; prints the error and returns false when the text is wrong.
bool seeds_of(const RunArgs& args, std::vector<uint64_t>& seeds) {
  if (args.seeds.empty()) return true;
  try {
    seeds = parse_seeds(args.seeds);
    return true;
  } catch (const Error& e) {
    std::fprintf(stderr, "pipe: error: %s\n", e.what());
    return false;
  }
}

constexpr const char* kSeedsHelp =
    "Run the graph once per graph seed, as one graph (1..10, 1,4,7 or 1..3,10): seed S's stages are seedS/<stage>, "
    "seeded and cached as in the file with seed: S; tables of the last stages are aggregated over the seeds into seeds/";

}  // namespace

void add_run_commands(CLI::App& app, Session& session, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Validate a graph file, then run it (cached stages are reused)");
  run->add_option("file", args->file, "The graph file (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--set", args->overrides, "Override a parameter: stage.param=value (repeatable)")->type_name("S.P=V");
  run->add_option("-j,--jobs", args->jobs, "Stages run in parallel (default: the number of cores)");
  run->add_flag("--no-cache", args->no_cache, "Run every stage; neither read nor write the cache");
  run->add_option("--rerun", args->rerun, "Run this stage even if cached (repeatable)")->type_name("STAGE");
  run->add_flag("--explain", args->explain, "Say why each stage was or was not taken from the cache");
  run->add_option("--out", args->out, "Run directory (default: runs/<pipeline>/<timestamp>)");
  run->add_option("--cache-dir", args->cache_dir, "Cache directory")->capture_default_str();
  run->add_option("--seeds", args->seeds, kSeedsHelp)->type_name("SEEDS");
  run->callback([&session, &exit_code, args] {
    std::vector<uint64_t> seeds;
    if (!seeds_of(*args, seeds)) {
      exit_code = kExitConfig;
      return;
    }
    auto graph = load_graph(session, args->file, args->overrides, GraphPurpose::Run, seeds);
    if (!graph) {
      exit_code = kExitConfig;
      return;
    }
    // In a sweep, --rerun names a stage of every seed (x) or of one (seed7/x).
    std::set<std::string> rerun;
    for (const auto& id : args->rerun) {
      const size_t before = rerun.size();
      if (graph->find(id)) rerun.insert(id);
      for (uint64_t seed : seeds)
        if (graph->find(seed_prefix(seed) + "/" + id)) rerun.insert(seed_prefix(seed) + "/" + id);
      if (rerun.size() == before) {
        std::fprintf(stderr, "--rerun %s: no such stage in %s\n", id.c_str(), args->file.c_str());
        exit_code = kExitConfig;
        return;
      }
    }
    if (!args->out.empty()) try {
        require_fresh_run_dir(args->out);
      } catch (const Error& e) {
        std::fprintf(stderr, "pipe: error: %s\n", e.what());
        exit_code = kExitConfig;
        return;
      }
    RunOptions options;
    options.jobs = args->jobs;
    options.use_cache = !args->no_cache;
    options.rerun = std::move(rerun);
    options.explain = args->explain;
    options.out_dir = args->out;
    options.cache_dir = args->cache_dir;
    options.cancel = &g_cancel;
    options.level = session.quiet ? spdlog::level::warn : session.verbose > 1 ? spdlog::level::debug : spdlog::level::info;
    options.interactive = ::isatty(STDERR_FILENO);
    options.plugins = session.plugins_json();
    options.command_line = session.command_line;
    // Stages that keep caches of their own (TetGen's meshes) find them here, so that `pipe cache
    // gc|clear` cover them; set before any stage thread starts.
    if (args->no_cache) ::unsetenv("PIPE_STAGE_CACHE_DIR");
    else ::setenv("PIPE_STAGE_CACHE_DIR", std::filesystem::absolute(Cache(args->cache_dir).stage_caches()).c_str(), 1);
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    RunReport report = run_graph(*graph, session.registry(), options);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!session.quiet) std::fputs(summary_table(report).c_str(), stdout);
    for (const auto& s : report.stages)
      if (s.status == StageStatus::Failed) std::fprintf(stderr, "pipe: stage '%s' failed: %s\n", s.id.c_str(), s.error.c_str());
    if (report.exit_code == 130) std::fprintf(stderr, "pipe: cancelled\n");
    std::printf("run directory: %s\n", report.run_dir.string().c_str());
    for (const auto& t : report.seed_tables)
      std::printf("over %zu seed%s: %s\n", t.seeds.size(), t.seeds.size() == 1 ? "" : "s",
                  (report.run_dir / "seeds" / (t.name + ".csv")).string().c_str());
    for (const auto& e : report.seed_table_errors) std::fprintf(stderr, "pipe: error: %s\n", e.c_str());
    if (!report.report.empty()) std::printf("report: %s\n", report.report.string().c_str());
    exit_code = report.exit_code;
  });

  auto vargs = std::make_shared<RunArgs>();
  CLI::App* validate = app.add_subcommand("validate", "Check a graph file without running it; lists every error");
  validate->add_option("file", vargs->file, "The graph file (YAML)")->required()->check(CLI::ExistingFile);
  validate->add_option("--set", vargs->overrides, "Override a parameter: stage.param=value (repeatable)")->type_name("S.P=V");
  validate->add_option("--seeds", vargs->seeds, kSeedsHelp)->type_name("SEEDS");
  validate->callback([&session, &exit_code, vargs] {
    std::vector<uint64_t> seeds;
    if (!seeds_of(*vargs, seeds)) {
      exit_code = kExitConfig;
      return;
    }
    auto graph = load_graph(session, vargs->file, vargs->overrides, GraphPurpose::Check, seeds);
    if (!graph) {
      exit_code = kExitConfig;
      return;
    }
    if (seeds.empty()) std::printf("%s: valid, %zu stages\n", vargs->file.c_str(), graph->nodes.size());
    else
      std::printf("%s: valid, %zu stages over %zu seeds (%zu in all)\n", vargs->file.c_str(), graph->nodes.size() / seeds.size(),
                  seeds.size(), graph->nodes.size());
    for (const auto& t : graph->seed_tables) std::printf("  aggregated over seeds: %s\n", t.name.c_str());
    for (const auto& m : graph->matrices)
      std::printf("  %s: %s\n", m.str().c_str(), m.elements().c_str());
  });
}

}  // namespace v0
}  // namespace pipeline
