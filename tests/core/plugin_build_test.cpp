// Results are keyed on a plugin's build, not its bytes: an install rewrites a plugin's RPATH (and
// a strip drops sections) without changing its code, and its cached results must stay valid.
#include "engine/build_id.h"
#include "engine/hash.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace pipeline;
namespace fs = std::filesystem;

namespace {
const fs::path kBuiltPlugins = PIPE_BUILT_PLUGIN_DIR;

// A copy of a plugin whose bytes differ but whose build does not: its RPATH removed by CMake's
// own rewrite, which `cmake --install` applies to every plugin it installs.
void copy_with_other_bytes(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  const fs::path script = to.parent_path() / "remove_rpath.cmake";
  std::ofstream(script) << "file(RPATH_REMOVE FILE \"" << to.string() << "\")\n";
  const auto r = pipe_test::run_command("'" PIPE_TEST_CMAKE "' -P '" + script.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::remove(script);
}
}  // namespace

TEST(PluginBuild, TheBuildIdSurvivesAChangeOfBytesOutsideTheCode) {
  const fs::path plugin = kBuiltPlugins / "pipe-example.so";
  const std::string id = elf_build_id(plugin);
  ASSERT_GE(id.size(), 16u) << "the linker wrote no build ID into " << plugin;
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;

  pipe_test::TempDir dir;
  copy_with_other_bytes(plugin, dir / "copy.so");
  EXPECT_EQ(elf_build_id(dir / "copy.so"), id);
  EXPECT_NE(hash_path(dir / "copy.so"), hash_path(plugin));
}

TEST(PluginBuild, FilesWithoutABuildIdHaveNone) {
  pipe_test::TempDir dir;
  std::ofstream(dir / "text.so") << "not an ELF file\n";
  EXPECT_EQ(elf_build_id(dir / "text.so"), "");
  EXPECT_EQ(elf_build_id(dir / "missing.so"), "");
  // An ELF header cut after its magic, and one whose segment table lies past the end.
  std::string elf = io::read_file(kBuiltPlugins / "pipe-example.so").substr(0, 64);
  std::ofstream(dir / "cut.so", std::ios::binary) << elf.substr(0, 20);
  EXPECT_EQ(elf_build_id(dir / "cut.so"), "");
  std::ofstream(dir / "header.so", std::ios::binary) << elf;
  EXPECT_EQ(elf_build_id(dir / "header.so"), "");
}

TEST(PluginBuild, ResultsOfAPluginWhoseBytesChangedButNotItsBuildComeFromTheCache) {
  pipe_test::TempDir dir;
  fs::create_directories(dir / "plugins");
  fs::copy_file(kBuiltPlugins / "pipe-example.so", dir / "plugins" / "pipe-example.so");
  std::ofstream(dir / "g.yaml") << "pipeline: build\nstages:\n  m: {use: example.random_matrix, with: {rows: 2, cols: 2}}\n";
  const std::string run = "PIPE_PLUGIN_PATH='" + (dir / "plugins").string() + "' '" + pipe_test::pipe_binary().string() +
                          "' run '" + (dir / "g.yaml").string() + "' --cache-dir '" + (dir / "cache").string() + "' --out ";
  const auto first = pipe_test::run_command(run + "'" + (dir / "first").string() + "'");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("m: running"), std::string::npos) << first.output;

  copy_with_other_bytes(kBuiltPlugins / "pipe-example.so", dir / "plugins" / "pipe-example.so");
  const auto second = pipe_test::run_command(run + "'" + (dir / "second").string() + "'");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(second.output.find("m: running"), std::string::npos) << second.output;
}
