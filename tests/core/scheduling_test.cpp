// Scheduling: identical results for any --jobs, failures stop cleanly, Ctrl-C cancels.
#include "test_stages.h"
#include "test_env.h"

#include <gtest/gtest.h>

#include <thread>

using namespace pipeline;

namespace {
const char* kFanOut = R"(pipeline: fan
seed: 11
stages:
  a: {use: test.source, with: {n: 20}}
  b: {use: test.source, with: {n: 20}}
  c: {use: test.source, with: {n: 20, offset: 1}}
  d: {use: test.source, with: {n: 20}}
  ab: {use: test.add, in: {a: a.out, b: b.out}}
  cd: {use: test.add, in: {a: c.out, b: d.out}}
  all: {use: test.concat, in: {parts: [ab.sum, cd.sum, a.out]}}
)";
}

TEST(Scheduling, AnyJobCountGivesIdenticalOutputs) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, kFanOut);
  pipe_test::TempDir one, four;
  RunOptions o1, o4;
  o1.jobs = 1;
  o4.jobs = 4;
  RunReport r1 = pipe_test::run_quietly(g, *registry, one.path(), o1);
  RunReport r4 = pipe_test::run_quietly(g, *registry, four.path(), o4);
  ASSERT_EQ(r1.exit_code, 0);
  ASSERT_EQ(r4.exit_code, 0);
  EXPECT_EQ(r1.hashes, r4.hashes);
  const auto& all = dynamic_cast<const Matrix&>(*r1.outputs.back()[0]).data;
  EXPECT_EQ(all.rows(), 60);
  // Sources with the same parameters differ: each stage's RNG is seeded by its id.
  EXPECT_NE(r1.hashes[0], r1.hashes[1]);
}

TEST(Scheduling, AFailureNamesTheStageAndKeepsFinishedOutputs) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, R"(pipeline: f
stages:
  x: {use: test.source}
  bad: {use: test.fail, in: {in: x.out}}
  after: {use: test.count, in: {in: bad.out}}
)");
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.stages[0].status, StageStatus::Ran);
  EXPECT_EQ(r.stages[1].status, StageStatus::Failed);
  EXPECT_EQ(r.stages[1].error, "recording.csv row 3: NaN in column Fz");
  EXPECT_EQ(r.stages[2].status, StageStatus::NotRun);
  EXPECT_TRUE(std::filesystem::exists(r.run_dir / "outputs" / "x" / "out.npy"));
  const auto record = io::read_json(r.run_dir / "run.json");
  EXPECT_EQ(record["exit_status"], 1);
  EXPECT_EQ(record["stages"][1]["status"], "FAILED");
}

TEST(Scheduling, CancellationStopsRunningStagesAndStartsNoMore) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, R"(pipeline: c
stages:
  wait: {use: test.wait}
  after: {use: test.count, in: {in: wait.out}}
)");
  pipe_test::TempDir dir;
  std::atomic<bool> cancel{false};
  RunOptions options;
  options.cancel = &cancel;
  std::thread presser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path(), options);
  presser.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_EQ(r.stages[0].status, StageStatus::Cancelled);
  EXPECT_EQ(r.stages[1].status, StageStatus::Cancelled);
}

TEST(Scheduling, RunRecordHoldsResolvedConfigAndTimings) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: rec\nseed: 5\nstages:\n  p: {use: test.params, with: {count: 3}}\n");
  pipe_test::TempDir dir;
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(r.exit_code, 0);
  const auto record = io::read_json(r.run_dir / "run.json");
  const auto& with = record["config"]["stages"]["p"]["with"];
  EXPECT_EQ(with["count"], 3);
  EXPECT_EQ(with["mode"], "fast");  // every default filled in
  EXPECT_EQ(with["weights"], nlohmann::json({1.0, 2.0}));
  EXPECT_EQ(record["config"]["seed"], 5);
  EXPECT_TRUE(record["stages"][0]["seconds"].is_number());
  EXPECT_TRUE(std::filesystem::exists(r.run_dir / "log.txt"));
}
