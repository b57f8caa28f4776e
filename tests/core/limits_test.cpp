// Stage budgets (issue 24, item 6): `limits: {time: ..., memory: ...}` in a graph file runs the
// stage in a process of its own; exceeding a limit fails that stage with the stage, the limit and
// what it used in the message, the run says failed, and what finished stays in the cache.
#include "test_stages.h"
#include "engine/stage_limits.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

using namespace pipeline;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const StageReport& stage(const RunReport& r, const std::string& id) {
  for (const auto& s : r.stages)
    if (s.id == id) return s;
  throw std::runtime_error("no stage " + id);
}

std::string config_errors(const pipeline::HostRegistry& registry, const std::string& yaml) {
  try {
    pipe_test::graph_from_text(registry, yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Limits, TimeAndMemoryTakeAPositiveNumberAndAUnit) {
  std::string problem;
  EXPECT_EQ(parse_time_limit("90s", problem), 90.0);
  EXPECT_EQ(parse_time_limit("10m", problem), 600.0);
  EXPECT_EQ(parse_time_limit("1.5h", problem), 5400.0);
  EXPECT_EQ(parse_memory_limit("512M", problem), 512ull << 20);
  EXPECT_EQ(parse_memory_limit("8G", problem), 8ull << 30);
  EXPECT_EQ(parse_memory_limit("64K", problem), 64ull << 10);
  EXPECT_TRUE(problem.empty()) << problem;
  for (const char* bad : {"10", "0s", "-1m", "10 minutes", "m", "", "1e400s", "nans"}) {
    problem.clear();
    EXPECT_FALSE(parse_time_limit(bad, problem)) << bad;
    EXPECT_THAT(problem, HasSubstr("time limit")) << bad;
  }
  for (const char* bad : {"8", "8GB", "0G", "1K" /* below a page */, "-1G", "lots", "1e30G"}) {
    problem.clear();
    EXPECT_FALSE(parse_memory_limit(bad, problem)) << bad;
    EXPECT_THAT(problem, HasSubstr("memory limit")) << bad;
  }
}

TEST(Limits, BadLimitsAreConfigurationErrorsWithTheirPlace) {
  auto registry = pipe_test::make_test_registry();
  const std::string errors = config_errors(*registry,
                                           "pipeline: l\nstages:\n"
                                           "  a: {use: test.source, limits: {time: 10}}\n"
                                           "  b: {use: test.source, limits: {memory: 8GB, cpu: 2}}\n"
                                           "  c: {use: test.source, limits: 5m}\n"
                                           "  d: {use: test.handle, limits: {time: 1m}}\n");
  EXPECT_THAT(errors, HasSubstr("test.yaml:3:40: error: stage 'a': time limit '10' is not a positive number with a unit s, m or h"));
  EXPECT_THAT(errors, HasSubstr("test.yaml:4:42: error: stage 'b': memory limit '8GB'"));
  EXPECT_THAT(errors, HasSubstr("test.yaml:4:47: error: unknown limit 'cpu'"));
  EXPECT_THAT(errors, HasSubstr("test.yaml:5:33: error: 'limits' takes a map"));
  EXPECT_THAT(errors, HasSubstr("test.yaml:6:33: error: stage 'd' cannot take limits"));
  EXPECT_THAT(errors, HasSubstr("but output 'handle' is a TestHandle, which has no codec"));
}

TEST(Limits, AStageWithinItsLimitsRunsApartAndItsOutputsComeBackAndAreCached) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const char* yaml =
      "pipeline: within\nstages:\n"
      "  a: {use: test.allocate, with: {megabytes: 8}, limits: {time: 1m, memory: 1G}}\n"
      "  b: {use: test.add, in: {a: a.out, b: a.out}}\n";
  const Graph g = pipe_test::graph_from_text(*registry, yaml);
  EXPECT_EQ(g.resolved()["stages"]["a"]["limits"], nlohmann::json({{"time", "1m"}, {"memory", "1G"}}));
  const RunReport first = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(first.exit_code, 0) << stage(first, "a").error;
  EXPECT_EQ(stage(first, "a").status, StageStatus::Ran);
  EXPECT_EQ(stage(first, "a").warnings, std::vector<std::string>{"allocating 8 MiB"}) << "warnings come back from the child";
  const auto& sum = dynamic_cast<const Matrix&>(*first.outputs[1][0]);
  EXPECT_EQ(sum.data(0, 0), 16.0);
  // The child's log lines are in the run's log, under the stage's name.
  EXPECT_THAT(io::read_file(first.run_dir / "log.txt"), HasSubstr("[a] [warning] allocating 8 MiB"));
  EXPECT_FALSE(fs::exists(first.run_dir / ".tmp"));
  const RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(stage(second, "a").status, StageStatus::Cached);
  EXPECT_EQ(second.hashes[0], first.hashes[0]);
}

TEST(Limits, ArtifactsAStageWritesApartAreTheRunsAndTheCaches) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const Graph g = pipe_test::graph_from_text(*registry,
                                             "pipeline: apart\nstages:\n"
                                             "  w: {use: test.write_file, with: {text: from the child}, limits: {time: 1m}}\n"
                                             "  r: {use: test.read_file, in: {dir: w.dir}}\n");
  const RunReport first = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(first.exit_code, 0) << stage(first, "w").error << stage(first, "r").error;
  EXPECT_EQ(io::read_file(first.run_dir / "artifacts" / "w" / "data" / "greeting.txt"), "from the child");
  EXPECT_EQ(dynamic_cast<const Text&>(*first.outputs[1][0]).text, "from the child");
  // Taken from the cache, the artifacts come back into the new run.
  const RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(stage(second, "w").status, StageStatus::Cached);
  EXPECT_EQ(io::read_file(second.run_dir / "artifacts" / "w" / "data" / "greeting.txt"), "from the child");
}

TEST(Limits, AStagePastItsTimeLimitFailsAloneAndFinishedStagesStayCached) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  // test.wait sleeps 30 s unless cancelled; its limit stops it after one.
  const char* yaml =
      "pipeline: slow\nstages:\n"
      "  x: {use: test.source}\n"
      "  wait: {use: test.wait, limits: {time: 1s}}\n"
      "  after: {use: test.add, in: {a: x.out, b: wait.out}}\n";
  RunOptions options;
  options.jobs = 1;
  const auto started = std::chrono::steady_clock::now();
  const RunReport r = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, yaml), *registry, dir.path(), options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_LT(seconds, 20) << "the stage was stopped, not waited for";
  const StageReport& wait = stage(r, "wait");
  EXPECT_EQ(wait.status, StageStatus::Failed);
  EXPECT_THAT(wait.error, HasSubstr("stage 'wait' exceeded its time limit of 1s: stopped after"));
  EXPECT_EQ(stage(r, "after").status, StageStatus::NotRun);
  const auto record = io::read_json(r.run_dir / "run.json");
  EXPECT_EQ(record["status"], "failed");
  // The stage that finished is in the cache: without the slow stage the next run takes it from there.
  const RunReport next = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, "pipeline: slow\nstages:\n  x: {use: test.source}\n"),
                                                *registry, dir.path());
  EXPECT_EQ(stage(next, "x").status, StageStatus::Cached);
}

TEST(Limits, AStagePastItsMemoryLimitFailsWithWhatItUsed) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's allocator reports an allocation over the address-space limit and aborts
  // the process instead of throwing std::bad_alloc, so the stage dies by a signal, not by its budget.
  GTEST_SKIP() << "memory limits are not measurable under AddressSanitizer";
#endif
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const char* yaml =
      "pipeline: big\nstages:\n"
      "  x: {use: test.source}\n"
      "  big: {use: test.allocate, with: {megabytes: 2048}, limits: {memory: 256M}}\n";
  const RunReport r = pipe_test::run_quietly(pipe_test::graph_from_text(*registry, yaml), *registry, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  const StageReport& big = stage(r, "big");
  EXPECT_EQ(big.status, StageStatus::Failed);
  EXPECT_THAT(big.error, HasSubstr("stage 'big' exceeded its memory limit of 256M: an allocation beyond it failed"));
  EXPECT_THAT(big.error, HasSubstr("peak resident"));
  EXPECT_EQ(stage(r, "x").status, StageStatus::Ran);
  EXPECT_EQ(io::read_json(r.run_dir / "run.json")["status"], "failed");
  // The same stage within a larger budget succeeds: the limit, not the stage, failed it.
  const RunReport ok = pipe_test::run_quietly(
      pipe_test::graph_from_text(*registry, "pipeline: big\nstages:\n  big: {use: test.allocate, with: {megabytes: 64}, limits: {memory: 1G}}\n"),
      *registry, dir.path());
  EXPECT_EQ(ok.exit_code, 0) << stage(ok, "big").error;
}

TEST(Limits, AFailingStageUnderLimitsFailsWithItsOwnMessage) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const RunReport r = pipe_test::run_quietly(
      pipe_test::graph_from_text(*registry, "pipeline: f\nstages:\n  f: {use: test.fail, limits: {time: 1m}}\n"), *registry, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(stage(r, "f").error, "recording.csv row 3: NaN in column Fz");
}

TEST(Limits, AStageThatKillsItsProcessUnderLimitsFailsAloneWithTheSignal) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const RunReport r = pipe_test::run_quietly(
      pipe_test::graph_from_text(*registry, "pipeline: a\nstages:\n  x: {use: test.source}\n  a: {use: test.abort, limits: {time: 1m}}\n"),
      *registry, dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(stage(r, "a").error, HasSubstr("stage 'a' was ended by signal 6"));
  EXPECT_EQ(stage(r, "x").status, StageStatus::Ran);
}

TEST(Limits, CancellingARunStopsAStageRunningUnderLimits) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  std::atomic<bool> cancel{false};
  RunOptions options;
  options.cancel = &cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancel = true;
  });
  const auto started = std::chrono::steady_clock::now();
  const RunReport r = pipe_test::run_quietly(
      pipe_test::graph_from_text(*registry, "pipeline: c\nstages:\n  wait: {use: test.wait, limits: {time: 1h}}\n"), *registry, dir.path(),
      options);
  canceller.join();
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_EQ(stage(r, "wait").status, StageStatus::Cancelled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 20);
}
