// The `pipe` command end to end.
#include "test_env.h"
#include "engine/graph.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <thread>

using pipe_test::run_pipe;
namespace fs = std::filesystem;

namespace {
std::string hello() { return (pipe_test::source_dir() / "pipelines" / "hello.yaml").string(); }
}  // namespace

TEST(Cli, RunThenRerunFromCacheWithIdenticalOutputs) {
  pipe_test::TempDir dir;
  auto first = run_pipe("run " + hello() + " --out first -j 1", dir.path());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("halve   ran"), std::string::npos) << first.output;
  auto second = run_pipe("run " + hello() + " --out second -j 4 --explain", dir.path());
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("halve   cached"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("draw: cached (nothing changed)"), std::string::npos) << second.output;
  EXPECT_EQ(pipeline::io::read_file(dir / "first/outputs/halve/y.npy"), pipeline::io::read_file(dir / "second/outputs/halve/y.npy"));
  const auto record = pipeline::io::read_json(dir / "second" / "run.json");
  EXPECT_EQ(record["stages"][0]["cached"], true);
  EXPECT_EQ(record["plugins"].size() >= 1, true);
}

TEST(Cli, ConfigErrorsExitTwoAndListEveryError) {
  pipe_test::TempDir dir;
  pipeline::io::write_file_atomic(dir / "bad.yaml", R"(pipeline: bad
stages:
  draw: {use: example.random_matrx}
  double: {use: example.scale, with: {factr: 3}, in: {x: draw.matrix}}
)");
  auto r = run_pipe("validate bad.yaml", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.yaml:3:15: error: unknown stage type 'example.random_matrx' (did you mean 'example.random_matrix'?)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4:39: error: stage type 'example.scale' has no parameter 'factr' (did you mean 'factor'?)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("2 error(s)"), std::string::npos) << r.output;
  EXPECT_EQ(run_pipe("run bad.yaml", dir.path()).exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "runs"));  // nothing ran
}

TEST(Cli, ExecRoundTripThroughFiles) {
  pipe_test::TempDir dir;
  auto draw = run_pipe("exec example.random_matrix -p rows=2 -p cols=5 --seed 4 -o matrix=m.npy", dir.path());
  ASSERT_EQ(draw.exit_code, 0) << draw.output;
  auto scale = run_pipe("exec example.scale -i x=m.npy -p factor=-3 -o y=y.npy", dir.path());
  ASSERT_EQ(scale.exit_code, 0) << scale.output;
  const Eigen::MatrixXd m = pipeline::io::read_npy(dir / "m.npy");
  const Eigen::MatrixXd y = pipeline::io::read_npy(dir / "y.npy");
  EXPECT_EQ(m.rows(), 2);
  EXPECT_EQ(m.cols(), 5);
  EXPECT_EQ(y, -3 * m);
  EXPECT_EQ(pipeline::io::read_json(dir / "y.npy.meta.json")["type"], "Matrix");
  auto missing = run_pipe("exec example.scale -o y=z.npy", dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("required input 'x' (Matrix) is missing"), std::string::npos) << missing.output;
  auto bad = run_pipe("exec example.scale -i x=y.npy.meta.json -o y=z.npy", dir.path());
  EXPECT_EQ(bad.exit_code, 1);
}

// The stage gets -j/--threads as ctx.threads(), the machine's cores without it; 0 is refused.
TEST(Cli, ExecThreadsOptionSetsTheStagesThreadCount) {
  pipe_test::TempDir dir;
  const std::string plugins = "--plugin-path '" + (fs::path(PIPE_TEST_PLUGIN_DIR) / "threads").string() + "' ";
  auto threads_given = [&](const std::string& option) {
    auto r = run_pipe(plugins + "exec threads.count " + option + " -o threads=t.npy", dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.exit_code == 0 ? pipeline::io::read_npy(dir / "t.npy")(0, 0) : -1.0;
  };
  EXPECT_EQ(threads_given("--threads 3"), 3);
  EXPECT_EQ(threads_given("-j 7"), 7);
  EXPECT_EQ(threads_given(""), std::max(1u, std::thread::hardware_concurrency()));
  auto zero = run_pipe(plugins + "exec threads.count --threads 0 -o threads=t.npy", dir.path());
  EXPECT_NE(zero.exit_code, 0) << zero.output;
  EXPECT_NE(zero.output.find("--threads"), std::string::npos) << zero.output;
  auto help = run_pipe("exec --help");
  EXPECT_NE(help.output.find("-j,--threads"), std::string::npos) << help.output;
}

TEST(Cli, DescribePluginsAndGraph) {
  auto d = run_pipe("describe example.scale");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("factor"), std::string::npos);
  EXPECT_NE(d.output.find("range [-1000000, 1000000]"), std::string::npos) << d.output;
  EXPECT_EQ(run_pipe("describe example.scal").exit_code, 2);
  auto p = run_pipe("plugins");
  EXPECT_NE(p.output.find("example 1.0.0"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("Distribution"), std::string::npos);
  auto g = run_pipe("graph " + hello() + " --format dot");
  ASSERT_EQ(g.exit_code, 0) << g.output;
  EXPECT_NE(g.output.find("\"draw\" -> \"double\""), std::string::npos) << g.output;
  auto mm = run_pipe("graph " + hello() + " --format mermaid");
  EXPECT_NE(mm.output.find("double -->|y| halve"), std::string::npos) << mm.output;
  EXPECT_EQ(run_pipe("--version").exit_code, 0);
  EXPECT_EQ(run_pipe("run --help").exit_code, 0);
}

// A matrix stage is listed by `validate`, boxed by `graph`, printed node by node (with seeds) by
// `graph --format json`, and recorded in run.json and the report; its elements run as stages.
TEST(Cli, MatrixStagesAreShownCompactlyAndRunAsStages) {
  pipe_test::TempDir dir;
  pipeline::io::write_file_atomic(dir / "sweep.yaml", R"(pipeline: sweep
seed: 7
stages:
  draw: {use: example.random_matrix, with: {cols: 3}, matrix: {rows: [1, 2, 3, 4, 5]}}
  scale: {use: example.scale, in: {x: draw_2.matrix}, matrix: {factor: {half: 0.5, twice: 2}}}
)");
  auto v = run_pipe("validate sweep.yaml", dir.path());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("sweep.yaml: valid, 7 stages"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("draw[rows: 1..5]: 5 stages, draw_1 .. draw_5"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("scale[factor: half, twice]: 2 stages, scale_half, scale_twice"), std::string::npos) << v.output;
  auto g = run_pipe("graph sweep.yaml", dir.path());
  EXPECT_NE(g.output.find("subgraph \"cluster_draw\" {\n    label=\"draw[rows: 1..5]\";"), std::string::npos) << g.output;
  auto m = run_pipe("graph sweep.yaml --format mermaid", dir.path());
  EXPECT_NE(m.output.find("subgraph scale[\"scale[factor: half, twice]\"]\n    scale_half\n    scale_twice\n  end"), std::string::npos)
      << m.output;
  auto j = run_pipe("graph sweep.yaml --format json", dir.path());
  ASSERT_EQ(j.exit_code, 0) << j.output;
  const auto nodes = nlohmann::json::parse(j.output);
  EXPECT_EQ(nodes["stages"]["draw_3"]["with"]["rows"], 3);
  EXPECT_EQ(nodes["stages"]["draw_3"]["seed"], pipeline::stage_seed(7, "draw_3"));
  EXPECT_EQ(nodes["stages"]["scale_twice"]["in"]["x"], "draw_2.matrix");
  auto r = run_pipe("run sweep.yaml --out run -q", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "run/outputs/draw_5/matrix.npy"));
  const auto record = pipeline::io::read_json(dir / "run" / "run.json");
  EXPECT_EQ(record["config"]["matrices"]["scale"]["ids"], nlohmann::json({"scale_half", "scale_twice"}));
  EXPECT_NE(pipeline::io::read_file(dir / "run" / "report.html").find("<dt>matrix</dt><dd><code>draw[rows: 1..5]</code>: 5 stages"),
            std::string::npos);
}

// `pipe plugins` gives each stage a one-line summary: the doc's first sentence, not cut at the
// papers' "eq." or "e.g." and not empty when the doc is a single sentence.
TEST(Cli, PluginsSummariseEveryStageInOneSentence) {
  auto p = run_pipe("plugins");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  std::istringstream lines(p.output.substr(0, p.output.find("\nvalue types:")));
  int stages = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0) continue;  // a plugin's heading
    const size_t name_end = line.find(' ', 2);
    const std::string name = line.substr(2, name_end - 2);
    const size_t summary_begin = line.find_first_not_of(' ', name_end);
    ASSERT_NE(summary_begin, std::string::npos) << name << ": empty summary";
    const std::string summary = line.substr(summary_begin);
    ++stages;
    EXPECT_LE(summary.size(), 120u) << name << ": " << summary;
    EXPECT_TRUE(summary.back() == '.') << name << ": " << summary;
    for (const char* abbreviation : {" eq.", "e.g.", "i.e.", " Fig.", " sec."})
      EXPECT_FALSE(summary.size() >= 4 && summary.compare(summary.size() - std::strlen(abbreviation), std::string::npos,
                                                          abbreviation) == 0)
          << name << " is cut at an abbreviation: " << summary;
  }
  EXPECT_GE(stages, 2);
  EXPECT_NE(p.output.find("example.scale                Multiplies every entry of a matrix by a constant factor.\n"),
            std::string::npos)
      << p.output;
}

TEST(Cli, SetOverridesFromTheCommandLine) {
  pipe_test::TempDir dir;
  auto r = run_pipe("run " + hello() + " --set draw.rows=6 --out o --no-cache -q", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(pipeline::io::read_npy(dir / "o/outputs/draw/matrix.npy").rows(), 6);
}

// `--seeds`: every seed's stages in one run directory, the seed of the file's own run taken from
// its cache bit for bit, and the tables of the last stage aggregated over the seeds.
TEST(Cli, SeedSweepRunsEverySeedIntoOneRunDirectory) {
  pipe_test::TempDir dir;
  pipeline::io::write_file_atomic(dir / "trials.yaml", R"(pipeline: trials
seed: 2
stages:
  draw: {use: example.random_matrix, with: {rows: 2, cols: 2}}
  trials: {use: tables.trials, with: {trials: 40}}
)");
  const std::string plugins = "--plugin-path '" + (fs::path(PIPE_TEST_PLUGIN_DIR) / "seed_tables").string() + "' ";
  auto v = run_pipe(plugins + "validate trials.yaml --seeds 1..3", dir.path());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("trials.yaml: valid, 2 stages over 3 seeds (6 in all)\n  aggregated over seeds: trials.table"),
            std::string::npos) << v.output;
  ASSERT_EQ(run_pipe(plugins + "run trials.yaml --out single -q", dir.path()).exit_code, 0);
  auto r = run_pipe(plugins + "run trials.yaml --seeds 1..3 --out sweep", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("seed2/trials  cached"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seed3/trials  ran"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("over 3 seeds: sweep/seeds/trials.table.csv"), std::string::npos) << r.output;
  EXPECT_EQ(pipeline::io::read_file(dir / "single/outputs/trials/table.csv"),
            pipeline::io::read_file(dir / "sweep/outputs/seed2/trials/table.csv"));
  EXPECT_EQ(pipeline::io::read_file(dir / "single/outputs/draw/matrix.npy"),
            pipeline::io::read_file(dir / "sweep/outputs/seed2/draw/matrix.npy"));
  const pipeline::Table aggregate = pipeline::io::read_csv(dir / "sweep/seeds/trials.table.csv");
  double sum = 0, low = 1, high = 0;
  for (const char* seed : {"seed1", "seed2", "seed3"}) {
    const double rate = pipeline::io::read_csv(dir / "sweep/outputs" / seed / "trials/table.csv").numbers("rate")[0];
    sum += rate, low = std::min(low, rate), high = std::max(high, rate);
  }
  EXPECT_EQ(aggregate.strings("method")[0], "A");
  EXPECT_EQ(aggregate.numbers("seeds")[0], 3);
  EXPECT_NEAR(aggregate.numbers("rate_mean")[0], sum / 3, 1e-12);
  EXPECT_EQ(aggregate.numbers("rate_min")[0], low);
  EXPECT_EQ(aggregate.numbers("rate_max")[0], high);
  EXPECT_FALSE(fs::exists(dir / "sweep/seeds/draw.matrix.csv"));  // a matrix is no table
  const std::string page = pipeline::io::read_file(dir / "sweep/report.html");
  EXPECT_NE(page.find("trials.table <span class=\"facts\">over 3 seeds (1, 2, 3)</span>"), std::string::npos);
  // The report shows each seed's artifacts under its stage, as for any stage.
  EXPECT_NE(page.find("id=\"stage-seed2_trials-"), std::string::npos);

  // --rerun names a stage of every seed, or of one.
  auto all = run_pipe(plugins + "run trials.yaml --seeds 1,2 --rerun trials --out rerun-all", dir.path());
  EXPECT_NE(all.output.find("seed1/trials  ran"), std::string::npos) << all.output;
  EXPECT_NE(all.output.find("seed2/trials  ran"), std::string::npos) << all.output;
  auto one = run_pipe(plugins + "run trials.yaml --seeds 1,2 --rerun seed2/trials --out rerun-one", dir.path());
  EXPECT_NE(one.output.find("seed1/trials  cached"), std::string::npos) << one.output;
  EXPECT_NE(one.output.find("seed2/trials  ran"), std::string::npos) << one.output;
  auto unknown = run_pipe(plugins + "run trials.yaml --seeds 1,2 --rerun trails", dir.path());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--rerun trails: no such stage in trials.yaml"), std::string::npos) << unknown.output;
}

TEST(Cli, WrongSeedsAreAConfigurationErrorQuotingThem) {
  pipe_test::TempDir dir;
  for (const auto& [text, error] : std::vector<std::pair<std::string, std::string>>{
           {"1..x", "pipe: error: --seeds '1..x': 'x' is not a non-negative integer below 2^64 (write seeds as 1..10, 1,4,7 or 1..3,10)"},
           {"5..2", "pipe: error: --seeds '5..2': the range '5..2' runs backwards (write 2..5)"},
           {"1,1", "pipe: error: --seeds '1,1': seed 1 is given twice"}}) {
    auto r = run_pipe("run " + hello() + " --seeds " + text, dir.path());
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.output.find(error), std::string::npos) << r.output;
    EXPECT_EQ(run_pipe("validate " + hello() + " --seeds " + text, dir.path()).exit_code, 2) << text;
  }
  EXPECT_FALSE(fs::exists(dir / "runs"));  // nothing ran
}

TEST(Cli, CacheVerbs) {
  pipe_test::TempDir dir;
  ASSERT_EQ(run_pipe("run " + hello() + " -q", dir.path()).exit_code, 0);
  auto ls = run_pipe("cache ls", dir.path());
  EXPECT_NE(ls.output.find("3 entries"), std::string::npos) << ls.output;
  EXPECT_NE(run_pipe("cache gc", dir.path()).output.find("removed 0 entries"), std::string::npos);
  EXPECT_NE(run_pipe("cache clear", dir.path()).output.find("removed 3 entries"), std::string::npos);
}

TEST(Docs, WritingAPluginShowsTheCompiledExampleVerbatim) {
  const std::string guide = pipeline::io::read_file(pipe_test::source_dir() / "docs" / "writing-a-plugin.md");
  const std::string source = pipeline::io::read_file(pipe_test::source_dir() / "docs" / "example-plugin" / "example_plugin.cpp");
  EXPECT_NE(guide.find("```cpp\n" + source + "```"), std::string::npos)
      << "docs/writing-a-plugin.md must contain docs/example-plugin/example_plugin.cpp verbatim in a ```cpp block";
}
