// The cache: hits, misses keyed on what changed, corruption detected, explain.
#include "test_stages.h"
#include "engine/cache.h"
#include "test_env.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {
const char* kChain = R"(pipeline: chain
seed: 2
stages:
  x: {use: test.source, with: {n: 4}}
  counted: {use: test.count, in: {in: x.out}}
  y: {use: test.source, with: {n: 4, offset: 3}}
  sum: {use: test.add, in: {a: counted.out, b: y.out}}
)";

StageStatus status_of(const RunReport& r, const std::string& id) {
  for (const auto& s : r.stages)
    if (s.id == id) return s.status;
  return StageStatus::NotRun;
}
}  // namespace

TEST(Cache, SecondRunIsServedFromTheCache) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, kChain);
  pipe_test::TempDir dir;
  pipe_test::count_runs = 0;
  RunReport first = pipe_test::run_quietly(g, *registry, dir.path());
  RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  ASSERT_EQ(second.exit_code, 0);
  EXPECT_EQ(pipe_test::count_runs, 1);
  for (const auto& s : second.stages) EXPECT_EQ(s.status, StageStatus::Cached) << s.id;
  EXPECT_EQ(first.hashes, second.hashes);
  // Cached values are the same values.
  const auto& a = dynamic_cast<const Matrix&>(*first.outputs.back()[0]).data;
  const auto& b = dynamic_cast<const Matrix&>(*second.outputs.back()[0]).data;
  EXPECT_EQ(a, b);
  // Artifacts and warnings of cached stages are restored into the new run directory.
  EXPECT_TRUE(fs::exists(second.run_dir / "artifacts" / "counted" / "note.txt"));
}

TEST(Cache, ChangingAParameterRerunsOnlyThatStageAndItsConsumers) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  pipe_test::run_quietly(pipe_test::graph_from_text(*registry, kChain), *registry, dir.path());
  Graph changed = pipe_test::graph_from_text(*registry, kChain, {"y.offset=4"});
  RunOptions options;
  options.explain = true;
  RunReport r = pipe_test::run_quietly(changed, *registry, dir.path(), options);
  EXPECT_EQ(status_of(r, "x"), StageStatus::Cached);
  EXPECT_EQ(status_of(r, "counted"), StageStatus::Cached);
  EXPECT_EQ(status_of(r, "y"), StageStatus::Ran);
  EXPECT_EQ(status_of(r, "sum"), StageStatus::Ran);
  for (const auto& s : r.stages) {
    if (s.id == "y") {
      EXPECT_NE(s.explanation.find("params.offset 3.0 -> 4.0"), std::string::npos) << s.explanation;
    } else if (s.id == "sum") {
      EXPECT_NE(s.explanation.find("inputs.b"), std::string::npos) << s.explanation;
    } else if (s.id == "x") {
      EXPECT_EQ(s.explanation, "nothing changed");
    }
  }
}

TEST(Cache, NoCacheAndRerunRunStagesAgain) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, kChain);
  pipe_test::TempDir dir;
  pipe_test::count_runs = 0;
  pipe_test::run_quietly(g, *registry, dir.path());
  RunOptions rerun;
  rerun.rerun = {"counted"};
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path(), rerun);
  EXPECT_EQ(pipe_test::count_runs, 2);
  EXPECT_EQ(status_of(r, "counted"), StageStatus::Ran);
  EXPECT_EQ(status_of(r, "sum"), StageStatus::Cached);  // same input content: early cut-off
  RunOptions none;
  none.use_cache = false;
  r = pipe_test::run_quietly(g, *registry, dir.path(), none);
  EXPECT_EQ(pipe_test::count_runs, 3);
  for (const auto& s : r.stages) EXPECT_EQ(s.status, StageStatus::Ran);
}

TEST(Cache, ACorruptedEntryIsDetectedAndRecomputed) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, kChain);
  pipe_test::TempDir dir;
  RunReport first = pipe_test::run_quietly(g, *registry, dir.path());
  // Flip a byte in the cached payload of 'y'.
  const fs::path entry = dir / "cache" / "objects" / first.stages[2].key.substr(0, 2) / first.stages[2].key / "out.npy";
  ASSERT_TRUE(fs::exists(entry));
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-1, std::ios::end);
    f.put('\x7f');
  }
  RunReport second = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(second.exit_code, 0);
  EXPECT_EQ(status_of(second, "y"), StageStatus::Ran);
  EXPECT_EQ(first.hashes, second.hashes);  // recomputed, not the corrupt bytes
  const std::string log = io::read_file(second.run_dir / "log.txt");
  EXPECT_NE(log.find("corrupt cache entry"), std::string::npos);
  RunReport third = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(status_of(third, "y"), StageStatus::Cached);
}

TEST(Cache, InMemoryValuesAreNeverCached) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: m\nstages:\n  h: {use: test.handle}\n");
  pipe_test::TempDir dir;
  pipe_test::run_quietly(g, *registry, dir.path());
  RunReport r = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(r.stages[0].status, StageStatus::Ran);
}

TEST(Cache, EditingAFileNamedByAPathParameterReruns) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "input.txt", "one");
  const std::string yaml = "pipeline: p\nstages:\n  p: {use: test.params, with: {file: " + (dir / "input.txt").string() + "}}\n";
  Graph g = pipe_test::graph_from_text(*registry, yaml);
  pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(pipe_test::run_quietly(g, *registry, dir.path()).stages[0].status, StageStatus::Cached);
  io::write_file_atomic(dir / "input.txt", "two");
  EXPECT_EQ(pipe_test::run_quietly(g, *registry, dir.path()).stages[0].status, StageStatus::Ran);
}

TEST(Cache, GcKeepsWhatTheLatestRunsUse) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  pipe_test::run_quietly(pipe_test::graph_from_text(*registry, kChain), *registry, dir.path());
  pipe_test::run_quietly(pipe_test::graph_from_text(*registry, kChain, {"y.offset=9"}), *registry, dir.path());
  Cache cache(dir / "cache");
  EXPECT_EQ(cache.list().size(), 6u);
  EXPECT_EQ(cache.gc(), 2u);  // the first run's y and sum
  EXPECT_EQ(cache.list().size(), 4u);
}

// A plugin that was not rebuilt still makes other results when the shared SDK or vocabulary
// library it calls into changes (a plot, a codec): their builds are part of every stage's key.
TEST(Cache, KeysHoldTheBuildsOfTheSharedSdkAndVocabulary) {
  auto registry = pipe_test::make_test_registry();
  Graph g = pipe_test::graph_from_text(*registry, kChain);
  pipe_test::TempDir dir;
  ASSERT_EQ(pipe_test::run_quietly(g, *registry, dir.path()).exit_code, 0);
  const auto entry = Cache(dir / "cache").previous("chain", "x");
  ASSERT_TRUE(entry);
  const std::string libraries = entry->at("components").at("libraries").get<std::string>();
  EXPECT_NE(libraries.find("libpipe-sdk.so build-id "), std::string::npos) << libraries;
  EXPECT_NE(libraries.find("libpipe-vocab.so build-id "), std::string::npos) << libraries;
}

// A cache prepares its directories once; one removed while a run stores into it (another
// process's `pipe cache clear`) is made again, tag included, so the entry is stored and the cache
// stays one that gc and clear accept.
TEST(Cache, AStoreIntoACacheRemovedSinceItsFirstStoreMakesItAgain) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  Cache cache(dir / "cache");
  const StageSpec& spec = registry->stage("test.source")->spec;
  const std::vector<ValuePtr> values{std::make_shared<const Matrix>(Eigen::MatrixXd::Ones(2, 2))};
  const CachedOutputs first = cache.store("aa11", {{"n", 1}}, spec, values, *registry, {});
  EXPECT_TRUE(fs::exists(first.entry / "manifest.json"));
  fs::remove_all(dir / "cache");
  const CachedOutputs second = cache.store("bb22", {{"n", 2}}, spec, values, *registry, {});
  EXPECT_TRUE(fs::exists(second.entry / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "cache" / "CACHEDIR.TAG"));
  EXPECT_EQ(second.hashes, first.hashes);
  std::string why;
  EXPECT_TRUE(cache.load("bb22", spec, *registry, {}, why).has_value()) << why;
  EXPECT_NO_THROW(cache.gc());
}
