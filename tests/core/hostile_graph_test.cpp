// What a graph file cannot do (docs/graph-files.md): name a stage or pipeline so that the engine
// writes outside runs/ or the cache, make the report copy a file it did not write, run shell
// syntax, crash `pipe`, or exhaust memory with YAML aliases. Each case is a small graph file
// written here; each asserts the exit code, the located message, and that nothing appeared
// outside the directories the engine owns.
#include "test_stages.h"
#include "test_env.h"

#include "engine/confined_path.h"
#include "engine/identifier.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/yaml.h>

#include <gtest/gtest.h>

#include <chrono>

using namespace pipeline;
using pipe_test::run_pipe;
namespace fs = std::filesystem;

namespace {

std::string config_errors(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  auto registry = pipe_test::make_test_registry();
  try {
    pipe_test::graph_from_text(*registry, yaml, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Nested anchors, each a list of nine uses of the one before: 9^levels nodes from a few hundred bytes.
std::string alias_bomb(int levels) {
  std::string out = "  - &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= levels; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    out += "  - &l" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 9; ++k) out += ", " + prev;
    out += "]\n";
  }
  return out;
}

// The same as one flow map, as a --set value: {l0: &l0 [1, ...], l1: &l1 [*l0, ...], ...}.
std::string flow_alias_bomb(int levels) {
  std::string out = "{l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1]";
  for (int i = 1; i <= levels; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    out += ", l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 9; ++k) out += ", " + prev;
    out += "]";
  }
  return out + "}";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Identifiers, StageIdsAndPipelineNamesAreIdentifiers) {
  EXPECT_EQ(identifier_problem("forces_2-left"), "");
  EXPECT_EQ(identifier_problem("_x"), "");
  EXPECT_EQ(identifier_problem(std::string(64, 'a')), "");
  EXPECT_NE(identifier_problem(std::string(65, 'a')), "");
  for (const char* bad : {"", "/tmp/x", "../x", "a/b", "a.b", "2x", "-x", "a b", "'$(touch x)'", "caf\xc3\xa9"})
    EXPECT_NE(identifier_problem(bad), "") << bad;
}

TEST(Identifiers, ConfinedPathRefusesWhatLeadsOutside) {
  pipe_test::TempDir dir;
  fs::create_directories(dir / "root");
  EXPECT_EQ(confined_path(dir / "root", "a/b.json"), dir / "root" / "a/b.json");
  EXPECT_THROW(confined_path(dir / "root", "../x"), Error);
  EXPECT_THROW(confined_path(dir / "root", "/etc/passwd"), Error);
  EXPECT_THROW(confined_path(dir / "root", ""), Error);
  // A link inside the root that points out of it does not make a way out.
  fs::create_directory_symlink(dir.path(), dir / "root" / "up");
  EXPECT_THROW(confined_path(dir / "root", "up/x"), Error);
  EXPECT_THROW(confined_path(dir / "root", "a/./b"), Error);
  // The root itself may be a link (a cache on another disk).
  EXPECT_EQ(confined_path(dir / "root" / "up", "x"), dir / "root" / "up" / "x");
  // Below the run directory only the spelling is checked, without a system call.
  EXPECT_EQ(lexically_confined_path(dir / "root", "up"), dir / "root" / "up");
  for (const char* bad : {"", "../x", "a/../../x", "/etc/passwd", ".", "a/"})
    EXPECT_THROW(lexically_confined_path(dir / "root", bad), Error) << bad;
}

TEST(HostileGraph, AStageIdForgedInCodeCannotLeadTheRunsWritesOut) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  Graph g = pipe_test::graph_from_text(*registry, "pipeline: forged\nstages:\n  x: {use: test.write_file}\n");
  g.nodes[0].id = "../../escaped";
  const RunReport r = pipe_test::run_quietly(g, *registry, dir / "work");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.stages[0].error, "refusing to write")) << r.stages[0].error;
  EXPECT_FALSE(fs::exists(dir / "escaped"));
  EXPECT_FALSE(fs::exists(dir / "work" / "escaped"));
}

TEST(HostileGraph, StageIdsThatArePathsOrShellAreRefusedWithTheirLine) {
  pipe_test::TempDir dir;
  fs::create_directories(dir / "work");
  const fs::path outside = dir / "outside";
  io::write_file_atomic(dir / "work" / "g.yaml", "pipeline: hostile\nstages:\n  " + outside.string() +
                                                     ": {use: example.random_matrix}\n"
                                                     "  \"'$(touch injected)'\": {use: example.random_matrix}\n"
                                                     "  ../up: {use: example.random_matrix}\n");
  const auto r = run_pipe("run g.yaml", dir / "work");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "g.yaml:3:3: error: stage id '" + outside.string() + "' must start with a letter or '_'")) << r.output;
  EXPECT_TRUE(contains(r.output, "g.yaml:4:3: error: stage id ''$(touch injected)'' must start with a letter or '_'")) << r.output;
  EXPECT_TRUE(contains(r.output, "g.yaml:5:3: error: stage id '../up'")) << r.output;
  EXPECT_FALSE(fs::exists(outside));
  EXPECT_FALSE(fs::exists(dir / "outside.json"));  // the cache index of such a stage
  EXPECT_FALSE(fs::exists(dir / "work" / "injected"));
  EXPECT_FALSE(fs::exists(dir / "up"));
  EXPECT_FALSE(fs::exists(dir / "work" / "runs"));
  EXPECT_FALSE(fs::exists(dir / "work" / ".pipe"));
}

TEST(HostileGraph, PipelineNameCannotPlaceTheRunOutsideRuns) {
  pipe_test::TempDir dir;
  fs::create_directories(dir / "a" / "work");
  io::write_file_atomic(dir / "a" / "work" / "g.yaml", "pipeline: ../../../escape\nstages:\n  draw: {use: example.random_matrix}\n");
  const auto r = run_pipe("run g.yaml", dir / "a" / "work");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "g.yaml:1:11: error: pipeline name '../../../escape' must start with a letter or '_'")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "escape"));
  EXPECT_FALSE(fs::exists(dir / "a" / "work" / "runs"));
  // Named after its file, the name must be an identifier too.
  io::write_file_atomic(dir / "a" / "work" / "my graph.yaml", "stages:\n  draw: {use: example.random_matrix}\n");
  const auto unnamed = run_pipe("validate 'my graph.yaml'", dir / "a" / "work");
  EXPECT_EQ(unnamed.exit_code, 2) << unnamed.output;
  EXPECT_TRUE(contains(unnamed.output, "my graph.yaml:1:1: error: the pipeline is named after its file, but 'my graph' contains ' '"))
      << unnamed.output;
}

TEST(HostileGraph, RunDirectoryAndCacheIndexStayInsideTheirRoots) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const Graph g = pipe_test::graph_from_text(*registry, "pipeline: inside\nstages:\n  x: {use: test.source}\n");
  RunOptions options;
  options.console = false;
  options.runs_root = dir / "runs";
  options.cache_dir = dir / "cache";
  const RunReport report = run_graph(g, *registry, options);
  ASSERT_EQ(report.exit_code, 0);
  EXPECT_EQ(fs::weakly_canonical(report.run_dir).parent_path(), fs::weakly_canonical(dir / "runs" / "inside"));
  EXPECT_TRUE(fs::exists(dir / "cache" / "index" / "inside" / "x.json"));
  // A graph built in code (no graph file) is checked by the runner all the same.
  Graph forged = pipe_test::graph_from_text(*registry, "pipeline: forged\nstages:\n  x: {use: test.source}\n");
  forged.name = "../../forged";
  EXPECT_THROW(run_graph(forged, *registry, options), Error);
  EXPECT_FALSE(fs::exists(dir.path().parent_path() / "forged"));
}

TEST(HostileGraph, ReportInlinesOnlyFilesInTheStagesOwnArtifactDirectory) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "secret.md", "# SECRET-CONTENT\n");
  const Graph g = pipe_test::graph_from_text(
      *registry, "pipeline: art\nstages:\n  link: {use: test.link_artifact, with: {target: " + (dir / "secret.md").string() + "}}\n");
  for (int run = 0; run < 2; ++run) {  // ran, then from the cache
    const RunReport report = pipe_test::run_quietly(g, *registry, dir.path());
    ASSERT_EQ(report.exit_code, 0) << report.stages[0].error;
    EXPECT_EQ(report.stages[0].status, run == 0 ? StageStatus::Ran : StageStatus::Cached);
    const std::string page = io::read_file(report.report);
    EXPECT_TRUE(contains(page, "the stage&#39;s own notes") || contains(page, "the stage's own notes")) << "run " << run;
    EXPECT_FALSE(contains(page, "SECRET-CONTENT")) << "run " << run;
    if (run == 0) {
      EXPECT_TRUE(contains(page, "stolen.md <span class=\"facts\">(a symbolic link, not followed)")) << page;
    }
  }
  // The cache entry holds no link to publish.
  for (const auto& e : fs::recursive_directory_iterator(dir / "cache")) EXPECT_FALSE(e.is_symlink()) << e.path();
}

TEST(HostileGraph, AStageThrowingWhatIsNoStdExceptionFailsOnlyThatStage) {
  auto registry = pipe_test::make_test_registry();
  pipe_test::TempDir dir;
  const Graph g = pipe_test::graph_from_text(*registry, "pipeline: t\nstages:\n  x: {use: test.throw_int}\n");
  const RunReport report = pipe_test::run_quietly(g, *registry, dir.path());
  EXPECT_EQ(report.exit_code, 1);
  EXPECT_EQ(report.stages[0].status, StageStatus::Failed);
  EXPECT_EQ(report.stages[0].error, "threw an exception that is not a std::exception");
}

TEST(HostileGraph, MapParameterWithAListAsKeyIsAConfigurationError) {
  const std::string e = config_errors("pipeline: m\nstages:\n  p: {use: test.params, with: {extra: {[1, 2]: 3}}}\n");
  EXPECT_TRUE(contains(e, "test.yaml:3:32: error: parameter 'extra' (map): the key at line 3 is a list; map keys are plain names")) << e;
  const std::string stage_key = config_errors("pipeline: m\nstages:\n  [a, b]: {use: test.params}\n");
  EXPECT_TRUE(contains(stage_key, "test.yaml:3:3: error: a stage id is a plain name, not a list or map")) << stage_key;
}

TEST(HostileGraph, ExtendsThatIsNoReadableFileIsAConfigurationError) {
  pipe_test::TempDir dir;
  fs::create_directories(dir / "adir");
  fs::create_symlink("loop2.yaml", dir / "loop1.yaml");
  fs::create_symlink("loop1.yaml", dir / "loop2.yaml");
  const std::string long_name(300, 'x');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"adir", "is not a file"}, {long_name + ".yaml", "File name too long"}, {"loop1.yaml", "Too many levels of symbolic links"}};
  for (const auto& [target, message] : cases) {
    io::write_file_atomic(dir / "g.yaml", "extends: " + target + "\nstages: {}\n");
    const auto r = run_pipe("validate g.yaml", dir.path());
    EXPECT_EQ(r.exit_code, 2) << target << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "g.yaml:1:10: error:")) << r.output;
    EXPECT_TRUE(contains(r.output, message)) << r.output;
  }
}

TEST(HostileGraph, UncreatableRunDirectoryIsARuntimeErrorNamingIt) {
  pipe_test::TempDir dir;
  const auto r = run_pipe("run " + (pipe_test::source_dir() / "pipelines" / "hello.yaml").string() + " --out /dev/null/x", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "pipe: error: cannot create the run directory /dev/null/x: Not a directory")) << r.output;
  EXPECT_FALSE(contains(r.output, "terminate called")) << r.output;
}

TEST(HostileGraph, CacheVerbsSurviveStrayFilesAndDanglingLinks) {
  pipe_test::TempDir dir;
  ASSERT_EQ(run_pipe("run " + (pipe_test::source_dir() / "pipelines" / "hello.yaml").string() + " -q", dir.path()).exit_code, 0);
  const fs::path objects = dir / ".pipe" / "cache" / "objects";
  io::write_file_atomic(objects / "stray", "not an entry");
  fs::create_symlink("/nonexistent", objects / "zz");
  fs::create_directories(objects / "ab");
  fs::create_symlink("/nonexistent", objects / "ab" / "dangling");
  const auto ls = run_pipe("cache ls", dir.path());
  EXPECT_EQ(ls.exit_code, 0) << ls.output;
  EXPECT_TRUE(contains(ls.output, "3 entries")) << ls.output;
  const auto gc = run_pipe("cache gc", dir.path());
  EXPECT_EQ(gc.exit_code, 0) << gc.output;
  EXPECT_TRUE(contains(gc.output, "removed 0 entries")) << gc.output;
  EXPECT_FALSE(fs::exists(fs::symlink_status(objects / "stray")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(objects / "zz")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(objects / "ab" / "dangling")));
  EXPECT_TRUE(contains(run_pipe("cache ls", dir.path()).output, "3 entries"));
}

TEST(HostileGraph, CacheClearRemovesOnlyWhatTheCacheWrote) {
  pipe_test::TempDir dir;
  ASSERT_EQ(run_pipe("run " + (pipe_test::source_dir() / "pipelines" / "hello.yaml").string() + " -q --cache-dir .", dir.path()).exit_code, 0);
  io::write_file_atomic(dir / "mine.txt", "the user's file");
  const auto clear = run_pipe("cache clear --cache-dir .", dir.path());
  EXPECT_EQ(clear.exit_code, 0) << clear.output;
  EXPECT_TRUE(contains(clear.output, "removed 3 entries")) << clear.output;
  EXPECT_TRUE(fs::exists(dir / "mine.txt"));
  EXPECT_TRUE(fs::exists(dir / "runs"));
  EXPECT_FALSE(fs::exists(dir / "objects"));
  EXPECT_FALSE(fs::exists(dir / "index"));
}

TEST(HostileGraph, AliasBombIsRefusedQuicklyWithItsPlace) {
  pipe_test::TempDir dir;
  // 9^9 (387 million) nodes in about 500 bytes; on main this exhausted memory.
  io::write_file_atomic(dir / "g.yaml", "pipeline: bomb\ndescription:\n" + alias_bomb(9) + "stages:\n  draw: {use: example.random_matrix}\n");
  ASSERT_LT(fs::file_size(dir / "g.yaml"), 600u);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_pipe("validate g.yaml", dir.path());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "error: graph file refused: aliases expand to more than 20000 repeated nodes")) << r.output;
  EXPECT_TRUE(contains(r.output, "g.yaml:")) << r.output;
  EXPECT_LT(seconds, 60) << "not a speed target: only that it did not expand the aliases";
}

TEST(HostileGraph, YamlDepthNodeCountAndAliasesAreBounded) {
  const std::string deep = config_errors("pipeline: d\ndescription: " + std::string(100, '[') + std::string(100, ']') +
                                         "\nstages:\n  x: {use: test.source}\n");
  EXPECT_TRUE(contains(deep, "test.yaml:2:") && contains(deep, "maps and lists are nested more than 64 deep")) << deep;
  std::string big = "pipeline: n\ndescription:\n";
  for (int i = 0; i < 201000; ++i) big += "- 1\n";
  const std::string many = config_errors(big + "stages:\n  x: {use: test.source}\n");
  EXPECT_TRUE(contains(many, "the document has more than 200000 nodes")) << many.substr(0, 300);
  // --set values are YAML too, and aliases there expand where the engine copies a map parameter.
  const std::string set = config_errors("pipeline: s\nstages:\n  p: {use: test.params}\n",
                                        {"p.extra=" + flow_alias_bomb(6)});
  EXPECT_TRUE(contains(set, "--set p.extra=")) << set.substr(0, 300);
  EXPECT_TRUE(contains(set, "parameter 'extra' (map): aliases expand to more than 20000 repeated nodes")) << set.substr(0, 300);
}

TEST(HostileGraph, PluginConfigurationFilesAreBoundedToo) {
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "hand.yaml", "fingers:\n" + alias_bomb(9));
  try {
    io::read_yaml(dir / "hand.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir / "hand.yaml").string() + ":", 0), 0u) << m;
    EXPECT_TRUE(contains(m, ": refused: aliases expand to more than 20000 repeated nodes")) << m;
  }
}
