// Every class of configuration error: found before anything runs, all reported together, each
// with file:line:column and the offending key.
#include "test_stages.h"
#include "test_env.h"
#include "engine/data_root.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

using namespace pipeline;
using pipe_test::errors_of;
using pipe_test::graph_from_text;
using pipe_test::has_error;

TEST(Validation, ValidGraphBuildsInTopologicalOrder) {
  auto registry = pipe_test::make_test_registry();
  Graph g = graph_from_text(*registry, R"(
pipeline: t
seed: 3
stages:
  sum: {use: test.add, in: {a: x.out, b: y.out}}
  x:   {use: test.source}
  y:   {use: test.source, with: {n: 3, offset: 1.5}}
)");
  ASSERT_EQ(g.nodes.size(), 3u);
  EXPECT_EQ(g.nodes[2].id, "sum");
  EXPECT_EQ(g.nodes[1].params["offset"], 1.5);
  EXPECT_EQ(g.nodes[0].params["n"], 3);  // the default filled in
  EXPECT_NE(g.nodes[0].seed, g.nodes[1].seed);
}

TEST(Validation, YamlSyntaxErrorHasLineAndColumn) {
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.source\n  y: [\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(has_error(errors, "test.yaml:")) << errors[0];
  EXPECT_TRUE(has_error(errors, "YAML syntax"));
}

TEST(Validation, UnknownStageTypeSuggestsNearest) {
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.sourse}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:3:12: error: unknown stage type 'test.sourse' (did you mean 'test.source'?)"));
}

TEST(Validation, UnknownParameterSuggestsNearest) {
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.source, with: {ofset: 1}}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:3:32: error: stage type 'test.source' has no parameter 'ofset' (did you mean 'offset'?)"));
}

TEST(Validation, WrongParameterTypesAndRanges) {
  auto errors = errors_of(R"(pipeline: t
stages:
  p:
    use: test.params
    with:
      count: many
      rate: 1.5
      flag: maybe
      mode: slow
      weights: [1, 20]
      extra: 3
)");
  EXPECT_TRUE(has_error(errors, "test.yaml:6:7: error: parameter 'count' (int): expected an integer, got 'many'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:7:7: error: parameter 'rate' (float): 1.5 is above the maximum 1"));
  EXPECT_TRUE(has_error(errors, "test.yaml:8:7: error: parameter 'flag' (bool): expected true or false"));
  EXPECT_TRUE(has_error(errors, "test.yaml:9:7: error: parameter 'mode' (enum): 'slow' is not one of fast, exact"));
  EXPECT_TRUE(has_error(errors, "test.yaml:10:7: error: parameter 'weights' (list): element 1: 20 is above the maximum 10"));
  EXPECT_TRUE(has_error(errors, "test.yaml:11:7: error: parameter 'extra' (map): expected a map"));
  EXPECT_EQ(errors.size(), 6u);  // all collected, not only the first
}

// A path the stage reads is checked before anything runs; a path it writes (`file`) is not.
TEST(Validation, MissingInputFilesAreReportedBeforeAnythingRuns) {
  const pipe_test::TempDir dir;
  const std::string present = (dir / "present.yaml").string();
  io::write_file_atomic(present, "a: 1\n");
  auto errors = errors_of(R"(pipeline: t
stages:
  p:
    use: test.params
    with:
      config: )" + (dir / "hand.yaml").string() + R"(
      inputs: [)" + present + ", " + (dir / "gone.csv").string() + R"(]
      file: )" + (dir / "written.npy").string() + "\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:6:7: error: parameter 'config' (path): no such file or directory: " +
                                    (dir / "hand.yaml").string()));
  EXPECT_TRUE(has_error(errors, "test.yaml:7:7: error: parameter 'inputs' (list): element 1: no such file or directory: " +
                                    (dir / "gone.csv").string()));
  EXPECT_EQ(errors.size(), 2u);
  EXPECT_TRUE(errors_of("pipeline: t\nstages:\n  p: {use: test.params, with: {config: " + present + "}}\n").empty());
}

// `$data/...` names a file under the data root (--data, PIPE_DATA, ../shared/data), and a
// missing one says where the root is and how to move it.
TEST(Validation, DataPathsResolveUnderTheDataRootAndSayHowToSetIt) {
  const pipe_test::TempDir dir;
  const std::filesystem::path root = dir / "recordings";
  std::filesystem::create_directories(root / "openbottle");
  io::write_file_atomic(root / "openbottle" / "hand.yaml", "a: 1\n");
  set_data_root(root);
  EXPECT_EQ(data_root_origin(), "--data");
  EXPECT_EQ(data_path("$data/openbottle/hand.yaml"), root / "openbottle" / "hand.yaml");
  EXPECT_EQ(data_path("$data"), root);
  EXPECT_FALSE(data_path("$database/x").has_value());
  EXPECT_FALSE(data_path("data/x").has_value());
  EXPECT_TRUE(errors_of("pipeline: t\nstages:\n  p: {use: test.params, with: {config: $data/openbottle/hand.yaml}}\n").empty());

  const auto errors = errors_of("pipeline: t\nstages:\n  p: {use: test.params, with: {inputs: [$data/openbottle/robot]}}\n");
  EXPECT_TRUE(has_error(errors, "element 0: no such file or directory: " + (root / "openbottle" / "robot").string() + " ($data is " +
                                    root.string() + ", from --data; pass pipe --data DIR or set PIPE_DATA to the folder "
                                    "that holds 'openbottle/robot', see data/README.md)"));
  // A missing path outside the data root gets no hint.
  const auto outside = errors_of("pipeline: t\nstages:\n  p: {use: test.params, with: {config: " + (dir / "gone.yaml").string() + "}}\n");
  ASSERT_EQ(outside.size(), 1u);
  EXPECT_EQ(outside[0].find("$data is"), std::string::npos) << outside[0];
  set_data_root({});
  EXPECT_NE(data_root_origin(), "--data");
}

TEST(Validation, MissingRequiredInput) {
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.source}\n  s: {use: test.add, in: {a: x.out}}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:4:3: error: stage 's' (test.add) is missing required input 'b' (Matrix"));
}

TEST(Validation, TypeMismatchNamesBothTypes) {
  auto errors = errors_of("pipeline: t\nstages:\n  t: {use: test.text}\n  s: {use: test.add, in: {a: t.text, b: t.text}}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:4:30: error: type mismatch: t.text is a Text, but input 'a' of 's' takes a Matrix"));
}

TEST(Validation, UnknownStageAndPortReferences) {
  auto errors = errors_of(R"(pipeline: t
stages:
  x: {use: test.source}
  s: {use: test.add, in: {a: xx.out, b: x.outt, c: x.out}}
)");
  EXPECT_TRUE(has_error(errors, "test.yaml:4:30: error: input 'a' refers to unknown stage 'xx' (did you mean 'x'?)"));
  EXPECT_TRUE(has_error(errors, "test.yaml:4:41: error: stage 'x' (test.source) has no output 'outt' (did you mean 'out'?)"));
  EXPECT_TRUE(has_error(errors, "test.yaml:4:49: error: stage type 'test.add' has no input 'c'"));
}

TEST(Validation, DuplicateStageIds) {
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.source}\n  x: {use: test.text}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:4:3: error: duplicate stage id 'x' (first defined at test.yaml:3:3)"));
}

TEST(Validation, CycleNamesTheStagesOnIt) {
  auto errors = errors_of(R"(pipeline: t
stages:
  src: {use: test.source}
  a: {use: test.add, in: {a: src.out, b: c.sum}}
  b: {use: test.add, in: {a: a.sum, b: src.out}}
  c: {use: test.add, in: {a: b.sum, b: src.out}}
)");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(has_error(errors, "the graph has a cycle: "));
  EXPECT_TRUE(has_error(errors, "a -> b -> c -> a") || has_error(errors, "b -> c -> a -> b") || has_error(errors, "c -> a -> b -> c"))
      << errors[0];
}

TEST(Validation, UnknownKeysAndMissingUse) {
  auto errors = errors_of("pipeline: t\nstage:\n  x: 1\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:2:1: error: unknown top-level key 'stage' (did you mean 'stages'?)"));
  errors = errors_of("pipeline: t\nstages:\n  x: {with: {n: 2}}\n  y: {use: test.source, wiht: {}}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:3:3: error: stage 'x' has no 'use:'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:4:25: error: unknown key 'wiht' in stage 'y' (did you mean 'with'?)"));
}

TEST(Validation, SetOverridesAndReportsUnknownStage) {
  auto registry = pipe_test::make_test_registry();
  Graph g = graph_from_text(*registry, "pipeline: t\nstages:\n  x: {use: test.source}\n", {"x.n=7", "x.offset=2.5"});
  EXPECT_EQ(g.nodes[0].params["n"], 7);
  EXPECT_EQ(g.nodes[0].params["offset"], 2.5);
  auto errors = errors_of("pipeline: t\nstages:\n  x: {use: test.source}\n", {"y.n=7", "x.n=abc"});
  EXPECT_TRUE(has_error(errors, "--set y.n=7: error: no stage 'y' in pipeline 't'"));
  EXPECT_TRUE(has_error(errors, "--set x.n=abc: error: parameter 'n' (int): expected an integer, got 'abc'"));
}

TEST(Validation, ExtendsOverridesOneLine) {
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "base.yaml", R"(pipeline: base
seed: 1
stages:
  x: {use: test.source, with: {n: 2, offset: 1}}
  y: {use: test.source}
  s: {use: test.add, in: {a: x.out, b: y.out}}
)");
  io::write_file_atomic(dir / "variant.yaml", R"(pipeline: variant
extends: base.yaml
stages:
  x: {with: {n: 4}}
  y: {use: test.text}
)");
  auto registry = pipe_test::make_test_registry();
  Diagnostics d;
  PipelineDecl decl = load_pipeline(dir / "variant.yaml", d);
  ASSERT_TRUE(d.empty()) << d.str();
  EXPECT_EQ(decl.name, "variant");
  EXPECT_EQ(decl.seed, 1u);
  EXPECT_EQ(decl.files.size(), 2u);
  try {
    build_graph(decl, *registry);
    FAIL() << "the parent's wiring to y.out must not validate once y is a test.text";
  } catch (const ConfigError& e) {
    // The error points into the parent file, where the wiring was written.
    EXPECT_NE(e.diagnostics().str().find("base.yaml:6:40: error: stage 'y' (test.text) has no output 'out'; it has: text"),
              std::string::npos)
        << e.diagnostics().str();
  }
  io::write_file_atomic(dir / "variant.yaml", "pipeline: variant\nextends: base.yaml\nstages:\n  x: {with: {n: 4}}\n");
  Diagnostics d2;
  Graph g = build_graph(load_pipeline(dir / "variant.yaml", d2), *registry);
  const Node* x = g.find("x");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->params["n"], 4);
  EXPECT_EQ(x->params["offset"], 1.0);  // kept from the parent
}

TEST(Validation, ExtendsDropsAnInheritedInputOrParameter) {
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "base.yaml", R"(pipeline: base
stages:
  x: {use: test.source, with: {n: 2, offset: 1}}
  f: {use: test.fail, in: {in: x.out}}
)");
  // A variant can cut a connection of its parent (an input its own data replaces) and return a
  // parameter to the stage's default.
  io::write_file_atomic(dir / "variant.yaml", R"(pipeline: variant
extends: base.yaml
stages:
  x: {with: {offset: ~}}
  f: {in: {in: ~}}
)");
  Diagnostics d;
  PipelineDecl decl = load_pipeline(dir / "variant.yaml", d);
  ASSERT_TRUE(d.empty()) << d.str();
  EXPECT_EQ(decl.find("f")->in.count("in"), 0u);
  EXPECT_EQ(decl.find("x")->with.count("offset"), 0u);
  EXPECT_EQ(decl.find("x")->with.count("n"), 1u);
  auto registry = pipe_test::make_test_registry();
  Graph g = build_graph(decl, *registry);
  EXPECT_EQ(g.find("x")->params["offset"], 0.0) << "the stage's default";

  // Dropping what no parent set is a mistake worth naming.
  io::write_file_atomic(dir / "wrong.yaml", "pipeline: wrong\nextends: base.yaml\nstages:\n  g: {use: test.fail, in: {in: ~}}\n");
  Diagnostics d2;
  load_pipeline(dir / "wrong.yaml", d2);
  EXPECT_NE(d2.str().find("wrong.yaml:4:28: error: input 'in' of stage 'g' is dropped (~) but no parent graph connects it"),
            std::string::npos)
      << d2.str();
}

TEST(Validation, ExtendsLoopIsAnError) {
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "a.yaml", "extends: b.yaml\nstages: {}\n");
  io::write_file_atomic(dir / "b.yaml", "extends: a.yaml\nstages: {}\n");
  Diagnostics d;
  load_pipeline(dir / "a.yaml", d);
  EXPECT_NE(d.str().find("'extends' loops back to"), std::string::npos) << d.str();
}
