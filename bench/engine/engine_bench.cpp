// Engine overhead per stage: a 1000-stage chain and a 1000-wide fan-out of trivial stages, run
// without the cache (no I/O at all), with a cold cache (every stage stored) and a warm one
// (every stage loaded and verified). The counter per_stage (wall seconds per stage) is the figure to
// watch; the goal is under 50 µs per stage without cache I/O. The CPU column is the whole
// process's (every worker thread), which a loaded machine disturbs less than the wall time.
#include "engine/graph.h"
#include "engine/report_graph.h"
#include "engine/runner.h"

#include <pipe/sdk.h>

#include <benchmark/benchmark.h>

#include <random>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {

struct Pass : Stage {
  Pass() : Stage("bench.pass", "Passes a 1x1 matrix on (or makes one).") {}
  Input<Matrix> in = optional_input<Matrix>("in", "Optional input.");
  Output<Matrix> out = output<Matrix>("out", "A 1x1 matrix.");
  void run(Context& ctx) const override {
    ctx.set(out, ctx.has(in) ? ctx.get(in) : std::make_shared<const Matrix>(Eigen::MatrixXd::Ones(1, 1)));
  }
};

std::string chain_yaml(int n) {
  std::string y = "pipeline: chain\nstages:\n  s0: {use: bench.pass}\n";
  for (int i = 1; i < n; ++i) y += "  s" + std::to_string(i) + ": {use: bench.pass, in: {in: s" + std::to_string(i - 1) + ".out}}\n";
  return y;
}

std::string fan_yaml(int n) {
  std::string y = "pipeline: fan\nstages:\n  root: {use: bench.pass}\n";
  for (int i = 0; i < n; ++i) y += "  s" + std::to_string(i) + ": {use: bench.pass, in: {in: root.out}}\n";
  return y;
}

HostRegistry& registry() {
  static HostRegistry r;
  static const bool registered = [] {
    r.stage<Pass>();
    return true;
  }();
  (void)registered;
  return r;
}

Graph graph_of(const std::string& yaml) {
  Diagnostics d;
  return build_graph(parse_pipeline(yaml, "bench.yaml", fs::current_path(), d), registry());
}

enum class Mode { NoCache, ColdCache, WarmCache };

void run_bench(benchmark::State& state, const std::string& yaml, Mode mode) {
  const Graph g = graph_of(yaml);
  const fs::path root = fs::temp_directory_path() / ("pipe-bench-" + std::to_string(std::random_device()()));
  RunOptions options;
  options.console = false;
  options.save_outputs = false;
  options.jobs = static_cast<unsigned>(state.range(0));
  options.use_cache = mode != Mode::NoCache;
  options.cache_dir = root / "cache";
  int run = 0;
  if (mode == Mode::WarmCache) {
    options.out_dir = root / "warmup";
    run_graph(g, registry(), options);
  }
  for (auto _ : state) {
    if (mode == Mode::ColdCache) {
      state.PauseTiming();
      fs::remove_all(options.cache_dir);
      state.ResumeTiming();
    }
    options.out_dir = root / ("run" + std::to_string(run++));
    RunReport r = run_graph(g, registry(), options);
    if (r.exit_code != 0) state.SkipWithError("run failed");
  }
  state.counters["per_stage"] =
      benchmark::Counter(static_cast<double>(g.nodes.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  fs::remove_all(root);
}

// Graphviz's dot layout of the report's drawing alone, by stage count: what a drawing costs is
// why the report stops drawing graphs above report_graph.h's kMaxDrawnStages.
void draw_bench(benchmark::State& state, bool fan) {
  const int n = static_cast<int>(state.range(0));
  const Graph g = graph_of(fan ? fan_yaml(n - 1) : chain_yaml(n));
  RunReport run;
  run.stages.resize(g.nodes.size());
  for (auto& s : run.stages) s.status = StageStatus::Ran;
  for (auto _ : state) benchmark::DoNotOptimize(render_graph_svg(g, run));
  state.counters["per_stage"] =
      benchmark::Counter(static_cast<double>(g.nodes.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

static void BM_DrawGraph_Chain(benchmark::State& s) { draw_bench(s, false); }
static void BM_DrawGraph_FanOut(benchmark::State& s) { draw_bench(s, true); }
BENCHMARK(BM_DrawGraph_Chain)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DrawGraph_FanOut)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_Chain_NoCache(benchmark::State& s) { run_bench(s, chain_yaml(1000), Mode::NoCache); }
static void BM_FanOut_NoCache(benchmark::State& s) { run_bench(s, fan_yaml(1000), Mode::NoCache); }
static void BM_Chain_ColdCache(benchmark::State& s) { run_bench(s, chain_yaml(1000), Mode::ColdCache); }
static void BM_FanOut_ColdCache(benchmark::State& s) { run_bench(s, fan_yaml(1000), Mode::ColdCache); }
static void BM_Chain_WarmCache(benchmark::State& s) { run_bench(s, chain_yaml(1000), Mode::WarmCache); }
static void BM_FanOut_WarmCache(benchmark::State& s) { run_bench(s, fan_yaml(1000), Mode::WarmCache); }

BENCHMARK(BM_Chain_NoCache)->MeasureProcessCPUTime()->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FanOut_NoCache)->MeasureProcessCPUTime()->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Chain_ColdCache)->MeasureProcessCPUTime()->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_FanOut_ColdCache)->MeasureProcessCPUTime()->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Chain_WarmCache)->MeasureProcessCPUTime()->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_FanOut_WarmCache)->MeasureProcessCPUTime()->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
