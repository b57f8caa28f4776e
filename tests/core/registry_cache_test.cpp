// The registry cache and lazy plugin loading: entries are trusted only while the file is the
// same, a bad entry is rebuilt, a command dlopens only the plugins it uses, and lazy loading
// reports the same problems and keeps the same winners as loading everything in order.
#include "engine/plugin_catalog.h"
#include "engine/registry_cache.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {
const fs::path kTestPlugins = PIPE_TEST_PLUGIN_DIR;
const fs::path kBuiltPlugins = PIPE_BUILT_PLUGIN_DIR;

// The entries, not the stage specs files beside them (cached_specs_test.cpp).
std::vector<fs::path> cache_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().find(".specs.json") == std::string::npos) files.push_back(e.path());
  return files;
}

// `pipe` with a private registry cache; stdout and stderr together.
pipe_test::CommandResult pipe_with_cache(const fs::path& cache, const std::string& arguments, const fs::path& cwd = {}) {
  std::string line = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  line += "XDG_CACHE_HOME='" + cache.string() + "' '" + pipe_test::pipe_binary().string() + "' " + arguments;
  return pipe_test::run_command(line);
}

std::vector<std::string> dlopened(const std::string& output) {
  std::vector<std::string> files;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("pipe: debug: dlopen ", 0) == 0) files.push_back(line.substr(20, line.find(' ', 20) - 20));
  return files;
}

std::string filename(const std::string& path) { return fs::path(path).filename().string(); }
}  // namespace

TEST(RegistryCache, RecordsWhatAPluginRegistersAndTrustsItWhileTheFileIsTheSame) {
  pipe_test::TempDir cache;
  const fs::path file = fs::canonical(kBuiltPlugins / "pipe-example.so");
  EntrySource source{};
  const RegistryEntry first = registry_entry(file, cache.path(), &source);
  EXPECT_EQ(source, EntrySource::Scanned);
  ASSERT_TRUE(first.accepted) << (first.errors.empty() ? "" : first.errors[0]);
  EXPECT_EQ(first.name, "example");
  EXPECT_EQ(first.version, "1.0.0");
  EXPECT_NE(std::find(first.stages.begin(), first.stages.end(), "example.scale"), first.stages.end());
  ASSERT_EQ(cache_files(cache.path()).size(), 1u);

  const RegistryEntry second = registry_entry(file, cache.path(), &source);
  EXPECT_EQ(source, EntrySource::Cached);
  EXPECT_EQ(second.stages, first.stages);
  EXPECT_EQ(second.content_hash, first.content_hash);
}

TEST(RegistryCache, ACorruptOrTruncatedEntryIsRebuiltNotTrusted) {
  pipe_test::TempDir cache;
  const fs::path file = fs::canonical(kTestPlugins / "test_plugin_dup_a.so");
  const RegistryEntry scanned = registry_entry(file, cache.path());
  const fs::path entry = cache_files(cache.path()).at(0);
  const std::string good = io::read_file(entry);
  // Numbers where integers belong (a float cast to an integer type beyond its range is undefined
  // behaviour, which the sanitizer build reports): the format, and the file's recorded size.
  nlohmann::json as_json = nlohmann::json::parse(good);
  nlohmann::json float_format = as_json, float_size = as_json;
  float_format["format"] = 1e20;
  float_size["identity"]["size"] = 1e30;
  for (const std::string& bad : {std::string("{not json"), good.substr(0, good.size() / 2), std::string("{\"format\": 2}"),
                                 std::string("[]"), std::string(), float_format.dump(), float_size.dump()}) {
    io::write_file_atomic(entry, bad);
    EntrySource source{};
    const RegistryEntry rebuilt = registry_entry(file, cache.path(), &source);
    EXPECT_EQ(source, EntrySource::Scanned) << bad;
    EXPECT_EQ(rebuilt.stages, scanned.stages);
    EXPECT_EQ(io::read_file(entry), good);  // written again, whole
  }
}

TEST(RegistryCache, ARefusedFileIsCachedWithTheLoadersLine) {
  pipe_test::TempDir cache;
  const fs::path file = fs::canonical(kTestPlugins / "test_plugin_bad_abi.so");
  HostRegistry registry;
  PluginSet set;
  ASSERT_FALSE(load_plugin_file(registry, file, set));
  registry_entry(file, cache.path());
  EntrySource source{};
  const RegistryEntry cached = registry_entry(file, cache.path(), &source);
  EXPECT_EQ(source, EntrySource::Cached);
  EXPECT_FALSE(cached.accepted);
  EXPECT_EQ(cached.errors, set.errors);
}

// A new process each time: within one, dlopen would return the first file loaded under a path.
TEST(RegistryCache, AChangedPluginFileIsRescannedATouchedOneOnlyRehashed) {
  pipe_test::TempDir cache, plugins;
  const fs::path file = plugins / "pipe-mine.so";
  fs::copy_file(kTestPlugins / "artifacts" / "test_plugin_artifacts.so", file);
  auto entry_line = [&](const pipe_test::CommandResult& r) {
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);)
      if (line.find("registry cache: " + fs::canonical(file).string()) != std::string::npos) return line;
    return std::string("(no line)");
  };
  const std::string plugins_cmd = "--plugin-path '" + plugins.path().string() + "' -vv plugins";
  auto first = pipe_with_cache(cache.path(), plugins_cmd);
  EXPECT_NE(entry_line(first).find("scanned"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("artifacts 0.3.0"), std::string::npos) << first.output;
  auto again = pipe_with_cache(cache.path(), plugins_cmd);
  EXPECT_NE(entry_line(again).find(" cached"), std::string::npos) << again.output;

  fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(5));
  auto touched = pipe_with_cache(cache.path(), plugins_cmd);
  EXPECT_NE(entry_line(touched).find("identity changed, content the same"), std::string::npos) << touched.output;

  // Another plugin under the same name, size differing: its stages, not the old ones.
  fs::copy_file(kTestPlugins / "test_plugin_dup_a.so", plugins / "new.tmp");
  fs::rename(plugins / "new.tmp", file);
  auto changed = pipe_with_cache(cache.path(), "--plugin-path '" + plugins.path().string() + "' -vv describe dup.nothing");
  EXPECT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(entry_line(changed).find("scanned"), std::string::npos) << changed.output;
  EXPECT_NE(changed.output.find("plugin dup 1.0"), std::string::npos) << changed.output;
  EXPECT_EQ(pipe_with_cache(cache.path(), "--plugin-path '" + plugins.path().string() + "' describe artifacts.plot").exit_code, 2);
}

TEST(RegistryCache, ExecAndRunDlopenOnlyThePluginOfTheirStagesDescribeNone) {
  pipe_test::TempDir cache, dir;
  ASSERT_EQ(pipe_with_cache(cache.path(), "plugins").exit_code, 0);  // fills the cache
  auto draw = pipe_with_cache(cache.path(), "-vv exec example.random_matrix -p rows=3 -p cols=2 -o matrix=m.npy", dir.path());
  ASSERT_EQ(draw.exit_code, 0) << draw.output;
  auto files = dlopened(draw.output);
  ASSERT_EQ(files.size(), 1u) << draw.output;
  EXPECT_EQ(filename(files[0]), "pipe-example.so");
  EXPECT_EQ(draw.output.find("scanned"), std::string::npos) << draw.output;  // every entry came from the cache

  const std::string hello = (pipe_test::source_dir() / "pipelines" / "hello.yaml").string();
  auto r = pipe_with_cache(cache.path(), "-vv run " + hello + " -q", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  files = dlopened(r.output);
  ASSERT_EQ(files.size(), 1u) << r.output;
  EXPECT_EQ(filename(files[0]), "pipe-example.so");
  // Validating, or describing a stage of another plugin, loads none (cached_specs_test.cpp): not
  // the cluster plugin, nor the nn plugin and libtorch.
  if (!fs::exists(fs::path(kBuiltPlugins) / "pipe-cluster.so")) GTEST_SKIP() << "built without the plugins (PIPE_BUILD_PLUGINS=OFF)";
  auto describe = pipe_with_cache(cache.path(), "-vv describe cluster.kmeans");
  EXPECT_EQ(describe.exit_code, 0) << describe.output;
  EXPECT_EQ(dlopened(describe.output).size(), 0u) << describe.output;
}

// Lazy loading prints what loading every file in order prints, and the first file still wins.
TEST(PluginCatalog, ReportsTheSameProblemsAsLoadingEverythingInOrder) {
  HostRegistry eager;
  const PluginSet all = load_plugins(eager, {kTestPlugins});
  const std::set<std::string> expected(all.errors.begin(), all.errors.end());

  pipe_test::TempDir cache;
  for (int run = 0; run < 2; ++run) {  // scanned, then from the cache
    HostRegistry lazy;
    std::vector<std::string> printed;
    PluginCatalog catalog(lazy, plugin_files({kTestPlugins}), cache.path(), {[&](const std::string& l) { printed.push_back(l); }, {}});
    lazy.set_provider(&catalog);
    EXPECT_EQ(std::set<std::string>(printed.begin(), printed.end()), expected) << "run " << run;
    EXPECT_TRUE(catalog.loaded().loaded.empty());  // nothing dlopened yet
    const StageType* nothing = lazy.stage("dup.nothing");
    ASSERT_NE(nothing, nullptr);
    EXPECT_EQ(filename(nothing->file), "test_plugin_dup_a.so");
    ASSERT_EQ(catalog.loaded().loaded.size(), 1u);
    EXPECT_EQ(lazy.stage("dup.nothing_else"), nullptr);
    const std::vector<std::string> names = lazy.stage_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "dup.nothing"), names.end());
    catalog.load_all();
    EXPECT_EQ(catalog.loaded().loaded.size(), all.loaded.size());
    const auto errors = catalog.loaded().errors;
    EXPECT_EQ(std::set<std::string>(errors.begin(), errors.end()), expected);
    EXPECT_EQ(printed.size(), expected.size());  // each line once
  }
}

// A saved interface value names its implementation ("plugin.name" in its manifest): reading it
// loads the plugin that registers that implementation, and only that one.
TEST(PluginCatalog, AnImplementationLookupLoadsItsPluginOnly) {
  if (!fs::exists(fs::path(kBuiltPlugins) / "pipe-grammar.so")) GTEST_SKIP() << "built without the plugins (PIPE_BUILD_PLUGINS=OFF)";
  pipe_test::TempDir cache;
  ASSERT_EQ(pipe_with_cache(cache.path(), "plugins").exit_code, 0);  // entries without scanning here
  HostRegistry lazy;
  PluginCatalog catalog(lazy, plugin_files({kBuiltPlugins}), cache / "pipe" / "registry", {});
  lazy.set_provider(&catalog);
  const Implementation* earley = lazy.find_implementation("TopDownTerm", "grammar.earley_term");
  ASSERT_NE(earley, nullptr);
  EXPECT_EQ(earley->plugin, "grammar");
  ASSERT_EQ(catalog.loaded().loaded.size(), 1u);
  EXPECT_EQ(catalog.loaded().loaded[0].name, "grammar");
  EXPECT_EQ(lazy.find_implementation("TopDownTerm", "grammar.no_such_term"), nullptr);
  EXPECT_EQ(catalog.loaded().loaded.size(), 1u);

  // The interface type is built in, and saveable as soon as some plugin implements it, loaded
  // or not (as with every plugin loaded): a port of that type loads no plugin.
  HostRegistry fresh;
  PluginCatalog fresh_catalog(fresh, plugin_files({kBuiltPlugins}), cache / "pipe" / "registry", {});
  fresh.set_provider(&fresh_catalog);
  for (const char* interface_type : {"TopDownTerm", "BottomUpTerm"}) {
    const ValueType* term = fresh.value_type(interface_type);
    ASSERT_NE(term, nullptr);
    EXPECT_NE(term->info.codec, std::nullopt) << interface_type;
    EXPECT_TRUE(term->implemented) << interface_type;
  }
  EXPECT_TRUE(fresh_catalog.loaded().loaded.empty());
}
