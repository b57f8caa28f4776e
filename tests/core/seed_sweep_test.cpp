// Seed sweeps (`pipe run --seeds`): the seed list, the copies of the graph, their cache keys
// against the file with that seed, and the tables aggregated over the seeds.
#include "test_env.h"
#include "test_stages.h"

#include "engine/seed_sweep.h"
#include "engine/seed_tables.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/testing.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {

std::string seeds_error(const std::string& text) {
  try {
    parse_seeds(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

PipelineDecl decl_of(const std::string& yaml) {
  Diagnostics d;
  PipelineDecl decl = parse_pipeline(yaml, "test.yaml", fs::current_path(), d);
  EXPECT_TRUE(d.empty()) << d.str();
  return decl;
}

const char* kChain = R"(pipeline: chain
seed: 3
stages:
  a: {use: test.source, with: {n: 2}}
  b: {use: test.source, with: {n: 2, offset: 1}}
  sum: {use: test.add, in: {a: a.out, b: b.out}}
  t: {use: test.table}
)";

Table table_of(std::vector<std::string> names, std::vector<double> values) {
  Table t;
  t.add("name", std::move(names)).add("value", std::move(values));
  return t;
}

}  // namespace

TEST(SeedSweep, ParsesRangesListsAndBoth) {
  EXPECT_EQ(parse_seeds("1..3"), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(parse_seeds("1,4,7"), (std::vector<uint64_t>{1, 4, 7}));
  EXPECT_EQ(parse_seeds("1..3,10"), (std::vector<uint64_t>{1, 2, 3, 10}));
  EXPECT_EQ(parse_seeds(" 5 , 0 "), (std::vector<uint64_t>{5, 0}));
  EXPECT_EQ(parse_seeds("7"), (std::vector<uint64_t>{7}));
  EXPECT_EQ(parse_seeds("4..4"), (std::vector<uint64_t>{4}));
  EXPECT_EQ(parse_seeds("18446744073709551615"), (std::vector<uint64_t>{18446744073709551615u}));
  EXPECT_EQ(parse_seeds("0..999").size(), kMaxSweepSeeds);
}

TEST(SeedSweep, WrongSeedTextIsAnErrorQuotingIt) {
  EXPECT_EQ(seeds_error(""), "--seeds '': no seeds (write seeds as 1..10, 1,4,7 or 1..3,10)");
  EXPECT_EQ(seeds_error("1..x"), "--seeds '1..x': 'x' is not a non-negative integer below 2^64 (write seeds as 1..10, 1,4,7 or 1..3,10)");
  EXPECT_EQ(seeds_error("-1"), "--seeds '-1': '-1' is not a non-negative integer below 2^64 (write seeds as 1..10, 1,4,7 or 1..3,10)");
  EXPECT_NE(seeds_error("1.5").find("'1.5' is not a non-negative integer"), std::string::npos);
  EXPECT_NE(seeds_error("..3").find("'' is not a non-negative integer"), std::string::npos);
  EXPECT_NE(seeds_error("18446744073709551616").find("'18446744073709551616' is not a non-negative integer below 2^64"),
            std::string::npos);
  EXPECT_EQ(seeds_error("3..1"), "--seeds '3..1': the range '3..1' runs backwards (write 1..3)");
  EXPECT_EQ(seeds_error("1,,2"), "--seeds '1,,2': an empty item between commas (write seeds as 1..10, 1,4,7 or 1..3,10)");
  EXPECT_EQ(seeds_error("1,"), "--seeds '1,': an empty item between commas (write seeds as 1..10, 1,4,7 or 1..3,10)");
  EXPECT_EQ(seeds_error("1..3,2"), "--seeds '1..3,2': seed 2 is given twice");
  EXPECT_EQ(seeds_error("0..1000"), "--seeds '0..1000': the range '0..1000' has more than 1000 seeds");
  EXPECT_EQ(seeds_error("5000,0..999"), "--seeds '5000,0..999': more than 1000 seeds");
}

TEST(SeedSweep, EachCopyIsTheFileWithItsSeed) {
  auto registry = pipe_test::make_test_registry();
  const Graph sweep = build_sweep(decl_of(kChain), *registry, GraphPurpose::Run, {5, 9});
  ASSERT_EQ(sweep.nodes.size(), 8u);
  EXPECT_EQ(sweep.seeds, (std::vector<uint64_t>{5, 9}));
  for (uint64_t seed : {5u, 9u}) {
    PipelineDecl file = decl_of(kChain);
    file.seed = seed;
    const Graph one = build_graph(file, *registry);
    for (const Node& node : one.nodes) {
      const Node* copy = sweep.find(seed_prefix(seed) + "/" + node.id);
      ASSERT_NE(copy, nullptr) << node.id;
      EXPECT_EQ(copy->seed, node.seed) << node.id;
      EXPECT_EQ(copy->seed, stage_seed(seed, node.id));
      EXPECT_EQ(copy->graph_seed, seed);
      EXPECT_EQ(copy->params, node.params);
    }
  }
  // Each copy reads its own seed's stages.
  const Node* sum = sweep.find("seed9/sum");
  ASSERT_NE(sum, nullptr);
  EXPECT_EQ(sweep.nodes[sum->inputs[0][0].node].id, "seed9/a");
  EXPECT_EQ(sweep.nodes[sum->inputs[1][0].node].id, "seed9/b");
  EXPECT_EQ(sweep.resolved()["seeds"], nlohmann::json({5, 9}));
  EXPECT_FALSE(sweep.resolved().contains("seed"));
  // The evaluation is what no stage reads: sum's matrix is no table, t's table is aggregated.
  ASSERT_EQ(sweep.seed_tables.size(), 1u);
  EXPECT_EQ(sweep.seed_tables[0].name, "t.table");
  EXPECT_EQ(sweep.nodes[sweep.seed_tables[0].sources[1].node].id, "seed9/t");
}

// A sweep of one seed is a run of the file with that seed: the same keys, every stage a cache hit
// of that run, the same numbers.
TEST(SeedSweep, OneSeedSharesTheCacheOfTheFileWithThatSeed) {
  pipe_test::TempDir dir;
  auto registry = pipe_test::make_test_registry();
  PipelineDecl file = decl_of(kChain);
  file.seed = 7;
  const Graph one = build_graph(file, *registry);
  const RunReport first = pipe_test::run_quietly(one, *registry, dir.path());
  ASSERT_EQ(first.exit_code, 0);
  const Graph sweep = build_sweep(decl_of(kChain), *registry, GraphPurpose::Run, {7});
  const RunReport second = pipe_test::run_quietly(sweep, *registry, dir.path());
  ASSERT_EQ(second.exit_code, 0);
  ASSERT_EQ(second.stages.size(), first.stages.size());
  for (size_t i = 0; i < first.stages.size(); ++i) {
    EXPECT_EQ(second.stages[i].id, "seed7/" + first.stages[i].id);
    EXPECT_EQ(second.stages[i].key, first.stages[i].key) << first.stages[i].id;
    EXPECT_EQ(second.stages[i].status, StageStatus::Cached) << first.stages[i].id;
    EXPECT_EQ(second.hashes[i], first.hashes[i]) << first.stages[i].id;
  }
  EXPECT_EQ(io::read_file(second.run_dir / "outputs/seed7/sum/sum.npy"), io::read_file(first.run_dir / "outputs/sum/sum.npy"));
  // Another seed draws other numbers and has keys of its own.
  const RunReport other = pipe_test::run_quietly(build_sweep(decl_of(kChain), *registry, GraphPurpose::Run, {8}), *registry, dir.path());
  EXPECT_EQ(other.stages[0].status, StageStatus::Ran);
  EXPECT_NE(other.stages[0].key, first.stages[0].key);
}

TEST(SeedTables, MeanSpreadAndRangeOfEachCell) {
  const Table s1 = table_of({"a", "b"}, {0.5, 0.2}), s2 = table_of({"a", "b"}, {0.7, 0.4}), s3 = table_of({"a"}, {0.6});
  const SeedTables t = aggregate_over_seeds("t.table", {1, 2, 3}, {&s1, &s2, &s3});
  const Table& a = t.aggregate;
  EXPECT_EQ(a.names, (std::vector<std::string>{"name", "seeds", "value_mean", "value_sd", "value_min", "value_max"}));
  EXPECT_EQ(a.strings("name"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(a.numbers("seeds"), (std::vector<double>{3, 2}));
  EXPECT_NEAR(a.numbers("value_mean")[0], 0.6, 1e-12);
  EXPECT_NEAR(a.numbers("value_sd")[0], 0.1, 1e-12);  // sqrt((0.01 + 0 + 0.01) / 2)
  EXPECT_DOUBLE_EQ(a.numbers("value_min")[0], 0.5);
  EXPECT_DOUBLE_EQ(a.numbers("value_max")[0], 0.7);
  EXPECT_NEAR(a.numbers("value_mean")[1], 0.3, 1e-12);
  EXPECT_NEAR(a.numbers("value_sd")[1], std::sqrt(0.02), 1e-12);
  EXPECT_EQ(t.numeric, (std::vector<std::string>{"value"}));
  // Every seed's rows as they were, under their seed.
  EXPECT_EQ(t.per_seed.strings("seed"), (std::vector<std::string>{"1", "1", "2", "2", "3"}));
  EXPECT_EQ(t.per_seed.numbers("value"), (std::vector<double>{0.5, 0.2, 0.7, 0.4, 0.6}));
}

TEST(SeedTables, NotANumberIsLeftOutAndOneValueHasNoDeviation) {
  const double nan = std::nan("");
  const Table s1 = table_of({"a", "b"}, {nan, 0.25}), s2 = table_of({"a", "b"}, {nan, nan}), s3 = table_of({"a", "b"}, {0.5, nan});
  const Table& a = aggregate_over_seeds("t.table", {1, 2, 3}, {&s1, &s2, &s3}).aggregate;
  EXPECT_EQ(a.numbers("seeds"), (std::vector<double>{3, 3}));
  EXPECT_DOUBLE_EQ(a.numbers("value_mean")[0], 0.5);
  EXPECT_TRUE(std::isnan(a.numbers("value_sd")[0]));
  EXPECT_DOUBLE_EQ(a.numbers("value_min")[1], 0.25);
  // 0.692 three times: the mean is 0.692 and the deviation 0, not what the sum's rounding leaves.
  const Table e1 = table_of({"a"}, {0.692}), e2 = e1, e3 = e1;
  const Table& equal = aggregate_over_seeds("t.table", {1, 2, 3}, {&e1, &e2, &e3}).aggregate;
  EXPECT_EQ(equal.numbers("value_mean")[0], 0.692);
  EXPECT_EQ(equal.numbers("value_sd")[0], 0.0);
  const Table n1 = table_of({"a"}, {nan}), n2 = table_of({"a"}, {nan});
  const Table& none = aggregate_over_seeds("t.table", {1, 2}, {&n1, &n2}).aggregate;
  EXPECT_TRUE(std::isnan(none.numbers("value_mean")[0]));
  EXPECT_TRUE(std::isnan(none.numbers("value_max")[0]));
}

TEST(SeedTables, RepeatedKeysAndTablesWithoutTextAreMatchedByPosition) {
  const Table s1 = table_of({"a", "a"}, {1, 3}), s2 = table_of({"a", "a"}, {3, 5});
  const Table& a = aggregate_over_seeds("t.table", {1, 2}, {&s1, &s2}).aggregate;
  EXPECT_EQ(a.numbers("occurrence"), (std::vector<double>{1, 2}));
  EXPECT_EQ(a.numbers("value_mean"), (std::vector<double>{2, 4}));
  Table c1, c2;
  c1.add("loss", std::vector<double>{4, 2, 1});
  c2.add("loss", std::vector<double>{6, 2});
  const Table& curve = aggregate_over_seeds("fit.curve", {1, 2}, {&c1, &c2}).aggregate;
  EXPECT_EQ(curve.numbers("row"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(curve.numbers("seeds"), (std::vector<double>{2, 2, 1}));
  EXPECT_EQ(curve.numbers("loss_mean"), (std::vector<double>{5, 2, 1}));
}

TEST(SeedTables, TablesOfOtherColumnsAreAnErrorNamingThem) {
  const Table s1 = table_of({"a"}, {1});
  Table s2;
  s2.add("name", std::vector<std::string>{"a"}).add("rate", std::vector<double>{1});
  try {
    aggregate_over_seeds("t.table", {1, 4}, {&s1, &s2});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "the tables of 't.table' cannot be aggregated over seeds: seed 1's has the columns name (text), value "
                           "(numeric), but seed 4's name (text), rate (numeric)");
  }
}

// The cache's CSV reads a text column of numerals back as numbers; the rows still match.
TEST(SeedTables, AColumnOfNumeralsFromTheCacheMatchesItsTextAgain) {
  Table fresh, cached;
  fresh.add("bottle", std::vector<std::string>{"1", "2"}).add("rate", std::vector<double>{0.5, 1});
  cached.add("bottle", std::vector<double>{1, 2}).add("rate", std::vector<double>{0.25, 0.5});
  const SeedTables t = aggregate_over_seeds("t.table", {1, 2}, {&fresh, &cached});
  EXPECT_EQ(t.aggregate.strings("bottle"), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(t.aggregate.numbers("seeds"), (std::vector<double>{2, 2}));
  EXPECT_EQ(t.aggregate.numbers("rate_mean"), (std::vector<double>{0.375, 0.75}));
  EXPECT_EQ(t.per_seed.strings("bottle"), (std::vector<std::string>{"1", "2", "1", "2"}));
}

// The run writes the aggregate beside every seed's table, and the report shows it.
TEST(SeedTables, ASweepRunWritesThemAndTheReportShowsThem) {
  pipe_test::TempDir dir;
  auto registry = pipe_test::make_test_registry();
  const RunReport run = pipe_test::run_quietly(build_sweep(decl_of(kChain), *registry, GraphPurpose::Run, {1, 2, 3}), *registry, dir.path());
  ASSERT_EQ(run.exit_code, 0);
  ASSERT_EQ(run.seed_tables.size(), 1u);
  const Table aggregate = io::read_csv(run.run_dir / "seeds/t.table.csv");
  std::vector<double> a;
  for (const char* seed : {"seed1", "seed2", "seed3"})
    a.push_back(io::read_csv(run.run_dir / "outputs" / seed / "t/table.csv").numbers("value")[0]);
  EXPECT_NEAR(aggregate.numbers("value_mean")[0], (a[0] + a[1] + a[2]) / 3, 1e-12);
  EXPECT_DOUBLE_EQ(aggregate.numbers("value_max")[0], std::max({a[0], a[1], a[2]}));
  EXPECT_EQ(io::read_csv(run.run_dir / "seeds/t.table.per-seed.csv").rows(), 6u);
  const auto record = io::read_json(run.run_dir / "run.json");
  EXPECT_EQ(record["seed_tables"][0]["seeds"], nlohmann::json({1, 2, 3}));
  const std::string page = io::read_file(run.run_dir / "report.html");
  EXPECT_NE(page.find("<h3 id=\"seeds\">Across seeds</h3>"), std::string::npos);
  EXPECT_NE(page.find("t.table <span class=\"facts\">over 3 seeds (1, 2, 3)</span>"), std::string::npos);
  EXPECT_NE(page.find("<dt>seeds</dt><dd>[1,2,3]"), std::string::npos);
}

// A matrix over seed: whose elements are the last stages: their tables per combination of the
// other axes; one that feeds a stage is not aggregated (that stage pools them).
TEST(SeedTables, AMatrixOverSeedIsAggregatedPerOtherAxes) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = pipe_test::graph_from_text(*registry, R"(pipeline: m
stages:
  t: {use: test.table, matrix: {seed: [1, 2, 3]}}
  s: {use: test.source, matrix: {n: [1, 2], seed: [4, 5]}}
  fed: {use: test.table, matrix: {seed: [1, 2]}}
  read: {use: test.table, in: {after: fed_1.table}}
)");
  ASSERT_EQ(g.seed_tables.size(), 1u);
  EXPECT_EQ(g.seed_tables[0].name, "t.table");
  EXPECT_EQ(g.seed_tables[0].seeds, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(g.nodes[g.seed_tables[0].sources[2].node].id, "t_3");
  const Graph two = pipe_test::graph_from_text(*registry, R"(pipeline: m
stages:
  t: {use: test.table, matrix: {scale: {x: 1, y: 2}, seed: [1, 2]}}
)");
  ASSERT_EQ(two.seed_tables.size(), 2u);
  EXPECT_EQ(two.seed_tables[1].name, "t_y.table");
  EXPECT_EQ(two.nodes[two.seed_tables[1].sources[0].node].id, "t_y_1");
  EXPECT_EQ(two.nodes[two.seed_tables[1].sources[1].node].id, "t_y_2");
}

// A sweep's stage seed2/x leaves artifacts/seed2/x: the report shows it under the stage, per seed.
TEST(SeedSweep, TheReportShowsEverySeedsArtifacts) {
  pipe_test::TempDir dir;
  auto registry = pipe_test::make_test_registry();
  const Graph sweep = build_sweep(decl_of("pipeline: notes\nstages:\n  notes: {use: test.link_artifact, with: {target: " +
                                          (dir / "elsewhere.md").string() + "}}\n"),
                                  *registry, GraphPurpose::Run, {1, 2});
  const RunReport run = pipe_test::run_quietly(sweep, *registry, dir.path());
  ASSERT_EQ(run.exit_code, 0);
  ASSERT_TRUE(fs::exists(run.run_dir / "artifacts/seed2/notes/notes.md"));
  const std::string page = io::read_file(run.run_dir / "report.html");
  size_t shown = 0;
  for (size_t at = page.find("own notes"); at != std::string::npos; at = page.find("own notes", at + 1)) ++shown;
  EXPECT_EQ(shown, 2u);
  EXPECT_NE(page.find("href=\"artifacts/seed2/notes/notes.md\""), std::string::npos);
}
