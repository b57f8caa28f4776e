// Checking a graph from the stage specs the registry cache keeps: `validate`, `graph` and
// `describe` dlopen no plugin, report the same located errors as with the plugins loaded, and
// never check against the specs of a plugin file that has since been replaced.
#include "engine/graph.h"
#include "engine/plugin_catalog.h"
#include "engine/registry_cache.h"
#include "engine/spec_json.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {
const fs::path kTestPlugins = PIPE_TEST_PLUGIN_DIR;
const fs::path kBuiltPlugins = PIPE_BUILT_PLUGIN_DIR;

// Every mistake a graph of the example plugin's stages can hold, one or two a line.
const char* const kBadGraph = R"(pipeline: bad
seed: 1
stages:
  draw:   {use: example.random_matrix, with: {rows: 0, colls: 3}}
  double: {use: example.scale, with: {factor: many}, in: {x: draw.matrx}}
  halve:  {use: example.scale, in: {y: double.y}}
  third:  {use: example.scal}
  fourth: {use: example.scale, with: {factor: 2e6}, in: {x: [draw.matrix, double.y]}}
)";

std::vector<std::string> errors_building(const std::string& yaml, const HostRegistry& registry, GraphPurpose purpose) {
  Diagnostics d;
  const PipelineDecl decl = parse_pipeline(yaml, "bad.yaml", fs::current_path(), d);
  EXPECT_TRUE(d.empty()) << d.str();
  try {
    build_graph(decl, registry, purpose);
  } catch (const ConfigError& e) {
    std::vector<std::string> out;
    for (const auto& item : e.diagnostics().items()) out.push_back(item.str());
    return out;
  }
  return {};
}

pipe_test::CommandResult pipe_with_cache(const fs::path& cache, const std::string& arguments, const fs::path& cwd = {}) {
  std::string line = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  line += "XDG_CACHE_HOME='" + cache.string() + "' '" + pipe_test::pipe_binary().string() + "' " + arguments + " 2>&1";
  return pipe_test::run_command(line);
}

size_t count_lines_with(const std::string& output, const std::string& text) {
  size_t n = 0;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) n += line.find(text) != std::string::npos;
  return n;
}

std::string line_with(const std::string& output, const std::string& text) {
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);)
    if (line.find(text) != std::string::npos) return line;
  return "(no line with " + text + ")";
}
}  // namespace

TEST(CachedSpecs, ASpecReadBackIsThePluginsOwn) {
  pipe_test::TempDir cache;
  const fs::path file = fs::canonical(kBuiltPlugins / "pipe-example.so");
  registry_entry(file, cache.path());
  EntrySource source{};
  const RegistryEntry cached = registry_entry(file, cache.path(), &source);
  ASSERT_EQ(source, EntrySource::Cached);
  EXPECT_TRUE(cached.specs_kept);
  EXPECT_TRUE(cached.stage_specs.empty());  // not read until a command needs them
  const std::vector<StageSpec> specs = read_stage_specs(cached);
  ASSERT_EQ(specs.size(), cached.stages.size());

  HostRegistry loaded;
  PluginSet set;
  ASSERT_TRUE(load_plugin_file(loaded, file, set));
  for (const StageSpec& spec : specs) {
    const StageType* live = loaded.stage(spec.name);
    ASSERT_NE(live, nullptr) << spec.name;
    EXPECT_EQ(spec_to_json(spec), spec_to_json(live->spec)) << spec.name;
  }
  EXPECT_EQ(cached.value_types_without_codec, std::vector<std::string>{});
}

TEST(CachedSpecs, ASpecThatTextCannotHoldExactlyIsNotKept) {
  StageSpec spec;
  spec.name = "t.s";
  spec.params.push_back(ParamSpec{});
  spec.params[0].name = "p";
  spec.params[0].type = ParamType::Float;
  spec.params[0].default_value = 0.1;
  spec.params[0].min = -1.5;
  const auto kept = spec_to_json(spec);
  ASSERT_TRUE(kept);
  EXPECT_EQ(spec_to_json(spec_from_json(nlohmann::json::parse(kept->dump()))), kept);
  spec.params[0].max = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(spec_to_json(spec));
  spec.params[0].max.reset();
  spec.params[0].default_value = std::nan("");
  EXPECT_FALSE(spec_to_json(spec));
  EXPECT_THROW(spec_from_json(nlohmann::json{{"name", "t.s"}}), std::exception);
}

// The same file:line:column errors, in the same order, as building the graph to run it with the
// plugin loaded; and checking loads nothing.
TEST(CachedSpecs, CheckingAGraphGivesTheSameLocatedErrorsAsWithThePluginLoaded) {
  pipe_test::TempDir cache, plugins;
  fs::copy_file(kBuiltPlugins / "pipe-example.so", plugins / "pipe-example.so");
  HostRegistry eager;
  const PluginSet all = load_plugins(eager, {plugins.path()});
  ASSERT_EQ(all.loaded.size(), 1u);
  const std::vector<std::string> expected = errors_building(kBadGraph, eager, GraphPurpose::Run);
  ASSERT_EQ(expected.size(), 9u) << ::testing::PrintToString(expected);
  EXPECT_NE(expected[0].find("bad.yaml:4:"), std::string::npos) << expected[0];

  for (int run = 0; run < 2; ++run) {  // the entry scanned, then read from the cache
    HostRegistry lazy;
    PluginCatalog catalog(lazy, plugin_files({plugins.path()}), cache.path(), {});
    lazy.set_provider(&catalog);
    EXPECT_EQ(errors_building(kBadGraph, lazy, GraphPurpose::Check), expected) << "run " << run;
    EXPECT_TRUE(catalog.loaded().loaded.empty()) << "run " << run;
  }

  // A valid graph checked resolves as the run would resolve it, without stage instances.
  HostRegistry lazy;
  PluginCatalog catalog(lazy, plugin_files({plugins.path()}), cache.path(), {});
  lazy.set_provider(&catalog);
  Diagnostics d;
  const std::string hello = io::read_file(pipe_test::source_dir() / "pipelines" / "hello.yaml");
  const PipelineDecl decl = parse_pipeline(hello, "hello.yaml", fs::current_path(), d);
  const Graph checked = build_graph(decl, lazy, GraphPurpose::Check);
  const Graph to_run = build_graph(decl, eager, GraphPurpose::Run);
  EXPECT_EQ(checked.resolved(), to_run.resolved());
  for (const Node& node : checked.nodes) EXPECT_EQ(node.stage, nullptr);
  EXPECT_TRUE(catalog.loaded().loaded.empty());
}

TEST(CachedSpecs, ValidateGraphAndDescribeDlopenNoPlugin) {
  pipe_test::TempDir cache, dir;
  const std::string hello = (pipe_test::source_dir() / "pipelines" / "hello.yaml").string();
  for (const std::string& command : {"validate " + hello, "graph " + hello, std::string("describe example.scale")}) {
    auto cold = pipe_with_cache(cache.path(), "-vv " + command, dir.path());
    EXPECT_EQ(cold.exit_code, 0) << cold.output;
    auto warm = pipe_with_cache(cache.path(), "-vv " + command, dir.path());
    EXPECT_EQ(warm.exit_code, 0) << warm.output;
    EXPECT_EQ(count_lines_with(warm.output, "pipe: debug: dlopen "), 0u) << command << ":\n" << warm.output;
    EXPECT_EQ(count_lines_with(warm.output, "scanned"), 0u) << command << ":\n" << warm.output;
  }
  // Located errors from the cached specs, as the file has them.
  io::write_file_atomic(dir / "bad.yaml", kBadGraph);
  auto bad = pipe_with_cache(cache.path(), "-vv validate bad.yaml", dir.path());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(count_lines_with(bad.output, "pipe: debug: dlopen "), 0u) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml:4:"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("has no parameter 'colls' (did you mean 'cols'?)"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml: 9 error(s)"), std::string::npos) << bad.output;
  // A stage that runs loads its plugin, and only then.
  auto run = pipe_with_cache(cache.path(), "-vv run " + hello + " -q --no-cache", dir.path());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(count_lines_with(run.output, "pipe: debug: dlopen "), 1u) << run.output;
}

// A new process each time: within one, dlopen would return the first file loaded under a path.
TEST(CachedSpecs, AReplacedPluginIsRescannedAloneAndItsNewContractChecked) {
  pipe_test::TempDir cache, plugins, dir;
  const fs::path mine = plugins / "pipe-mine.so";
  fs::copy_file(kBuiltPlugins / "pipe-example.so", mine);
  fs::copy_file(kTestPlugins / "test_plugin_dup_a.so", plugins / "pipe-dup.so");
  io::write_file_atomic(dir / "g.yaml", "pipeline: g\nstages:\n  scale: {use: example.scale, with: {factor: 5, round: true}}\n");
  const std::string validate = "--plugin-path '" + plugins.path().string() + "' -vv validate g.yaml";
  const std::string mine_entry = "registry cache: " + fs::canonical(mine).string();
  const std::string dup_entry = "registry cache: " + fs::canonical(plugins / "pipe-dup.so").string();

  pipe_with_cache(cache.path(), validate, dir.path());  // fills the cache
  auto first = pipe_with_cache(cache.path(), validate, dir.path());
  EXPECT_EQ(first.exit_code, 2) << first.output;
  EXPECT_NE(line_with(first.output, mine_entry).find(" cached"), std::string::npos) << first.output;
  EXPECT_EQ(line_with(first.output, "has no parameter 'round'").rfind("g.yaml:3:", 0), 0u) << first.output;
  EXPECT_EQ(first.output.find("above the maximum"), std::string::npos) << first.output;

  // The next version under the same file name: a narrower factor range and a `round` parameter.
  fs::copy_file(kTestPlugins / "changed" / "test_plugin_example_changed.so", plugins / "new.tmp");
  fs::rename(plugins / "new.tmp", mine);
  auto changed = pipe_with_cache(cache.path(), validate, dir.path());
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(line_with(changed.output, mine_entry).find("scanned"), std::string::npos) << changed.output;
  EXPECT_NE(line_with(changed.output, dup_entry).find(" cached"), std::string::npos) << changed.output;
  EXPECT_EQ(count_lines_with(changed.output, "scanned"), 1u) << changed.output;
  EXPECT_EQ(count_lines_with(changed.output, "pipe: debug: dlopen "), 0u) << changed.output;
  EXPECT_EQ(line_with(changed.output, "parameter 'factor' (float): 5 is above the maximum 1").rfind("g.yaml:3:", 0), 0u)
      << changed.output;
  EXPECT_EQ(changed.output.find("no parameter 'round'"), std::string::npos) << changed.output;
}

// The specs sit in a file of their own beside the entry: one that is missing, corrupt or of
// other bytes of the plugin is not used; the plugin is loaded for its specs instead, with the
// same result.
TEST(CachedSpecs, ASpecsFileThatIsMissingCorruptOrForeignIsNotUsed) {
  pipe_test::TempDir cache, plugins, dir;
  fs::copy_file(kBuiltPlugins / "pipe-example.so", plugins / "pipe-mine.so");
  io::write_file_atomic(dir / "g.yaml", "pipeline: g\nstages:\n  scale: {use: example.scale, with: {factor: 5, round: true}}\n");
  const std::string validate = "--plugin-path '" + plugins.path().string() + "' -vv validate g.yaml";
  auto good = pipe_with_cache(cache.path(), validate, dir.path());
  EXPECT_EQ(good.exit_code, 2) << good.output;
  const fs::path registry = cache / "pipe" / "registry";
  // The entry of the copy: the one file whose specs name it.
  fs::path specs_file;
  for (const auto& e : fs::directory_iterator(registry))
    if (e.path().string().find(".specs.json") != std::string::npos &&
        io::read_file(e.path()).find(fs::canonical(plugins / "pipe-mine.so").string()) != std::string::npos)
      specs_file = e.path();
  ASSERT_FALSE(specs_file.empty());
  const std::string kept = io::read_file(specs_file);
  nlohmann::json foreign = nlohmann::json::parse(kept);
  foreign["content_hash"] = std::string(32, '0');
  auto errors_only = [](const std::string& output) {
    std::string out;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("g.yaml", 0) == 0) out += line + "\n";
    return out;
  };
  for (const std::string& bad : {std::string(), std::string("{\"format\""), foreign.dump(), std::string("-")}) {
    if (bad == "-") fs::remove(specs_file);
    else io::write_file_atomic(specs_file, bad);
    auto r = pipe_with_cache(cache.path(), validate, dir.path());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(errors_only(r.output), errors_only(good.output)) << bad;
    EXPECT_EQ(count_lines_with(r.output, "pipe: debug: dlopen "), 1u) << bad << ":\n" << r.output;
  }
  EXPECT_EQ(count_lines_with(good.output, "pipe: debug: dlopen "), 0u) << good.output;
}
