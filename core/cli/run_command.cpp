// `pipe run FILE` and `pipe validate FILE`.
#include "load_graph.h"
#include "session.h"

#include "engine/cache.h"
#include "engine/runner.h"

#include <pipe/error.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
};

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
  run->callback([&session, &exit_code, args] {
    auto graph = load_graph(session, args->file, args->overrides, GraphPurpose::Run);
    if (!graph) {
      exit_code = kExitConfig;
      return;
    }
    for (const auto& id : args->rerun)
      if (!graph->find(id)) {
        std::fprintf(stderr, "--rerun %s: no such stage in %s\n", id.c_str(), args->file.c_str());
        exit_code = kExitConfig;
        return;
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
    options.rerun.insert(args->rerun.begin(), args->rerun.end());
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
    if (!report.report.empty()) std::printf("report: %s\n", report.report.string().c_str());
    exit_code = report.exit_code;
  });

  auto vargs = std::make_shared<RunArgs>();
  CLI::App* validate = app.add_subcommand("validate", "Check a graph file without running it; lists every error");
  validate->add_option("file", vargs->file, "The graph file (YAML)")->required()->check(CLI::ExistingFile);
  validate->add_option("--set", vargs->overrides, "Override a parameter: stage.param=value (repeatable)")->type_name("S.P=V");
  validate->callback([&session, &exit_code, vargs] {
    auto graph = load_graph(session, vargs->file, vargs->overrides, GraphPurpose::Check);
    if (!graph) {
      exit_code = kExitConfig;
      return;
    }
    std::printf("%s: valid, %zu stages\n", vargs->file.c_str(), graph->nodes.size());
    for (const auto& m : graph->matrices)
      std::printf("  %s: %s\n", m.str().c_str(), m.elements().c_str());
  });
}

}  // namespace v0
}  // namespace pipeline
