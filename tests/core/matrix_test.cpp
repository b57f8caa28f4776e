// `matrix:` in graph files: a stage fanned out over parameter values or inputs is the same graph
// as the stages written out by hand (ids, seeds, parameters, wiring), and every misuse is a
// located error.
#include "test_stages.h"
#include "test_env.h"

#include <pipe/io.h>

#include <gtest/gtest.h>

using namespace pipeline;
using pipe_test::errors_of;
using pipe_test::graph_from_text;
using pipe_test::has_error;

namespace {

std::vector<std::string> ids_of(const Graph& g) {
  std::vector<std::string> ids;
  for (const auto& n : g.nodes) ids.push_back(n.id);
  return ids;
}

// "producer.port" of every edge into input `port` of node `id`.
std::vector<std::string> inputs_of(const Graph& g, const std::string& id, size_t port) {
  std::vector<std::string> out;
  for (const Edge& e : g.find(id)->inputs.at(port))
    out.push_back(g.nodes[e.node].id + "." + g.nodes[e.node].type->spec.outputs[e.port].name);
  return out;
}

}  // namespace

TEST(Matrix, ElementsAreTheStagesWrittenOutByHand) {
  auto registry = pipe_test::make_test_registry();
  const Graph by_hand = graph_from_text(*registry, R"(pipeline: t
seed: 5
stages:
  src_1: {use: test.source, with: {n: 1, offset: 0.5}}
  src_2: {use: test.source, with: {n: 2, offset: 0.5}}
  src_3: {use: test.source, with: {n: 3, offset: 0.5}}
  all: {use: test.concat, in: {parts: [src_1.out, src_2.out, src_3.out]}}
)");
  const Graph fanned = graph_from_text(*registry, R"(pipeline: t
seed: 5
stages:
  src: {use: test.source, with: {offset: 0.5}, matrix: {n: {"1": 1, "2": 2, "3": 3}}}
  all: {use: test.concat, in: {parts: src.out}}
)");
  ASSERT_EQ(ids_of(fanned), ids_of(by_hand));
  for (size_t i = 0; i < by_hand.nodes.size(); ++i) {
    EXPECT_EQ(fanned.nodes[i].seed, by_hand.nodes[i].seed) << by_hand.nodes[i].id;
    EXPECT_EQ(fanned.nodes[i].params, by_hand.nodes[i].params) << by_hand.nodes[i].id;
  }
  EXPECT_EQ(fanned.nodes[1].seed, stage_seed(5, "src_2"));
  EXPECT_EQ(inputs_of(fanned, "all", 0), (std::vector<std::string>{"src_1.out", "src_2.out", "src_3.out"}));
  ASSERT_EQ(fanned.matrices.size(), 1u);
  EXPECT_EQ(fanned.matrices[0].str(), "src[n: 1..3]");
  EXPECT_EQ(fanned.resolved()["matrices"]["src"]["ids"], nlohmann::json({"src_1", "src_2", "src_3"}));
  EXPECT_FALSE(by_hand.resolved().contains("matrices")) << "a graph without a matrix records what it always did";
}

TEST(Matrix, FirstAxisOutermostAndValuesAsTheirOwnLabels) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
stages:
  p: {use: test.params, matrix: {mode: [fast, exact], count: {one: 1, two: 2}}}
)");
  EXPECT_EQ(ids_of(g), (std::vector<std::string>{"p_fast_one", "p_fast_two", "p_exact_one", "p_exact_two"}));
  EXPECT_EQ(g.find("p_exact_two")->params["mode"], "exact");
  EXPECT_EQ(g.find("p_exact_two")->params["count"], 2);
  EXPECT_EQ(g.matrices[0].str(), "p[mode: fast, exact; count: one, two]");
}

TEST(Matrix, IdsPatternKeepsNamesWrittenWithoutSeparator) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
stages:
  src: {use: test.source, matrix: {n: {"1": 1, "2": 2}}, ids: "source{n}"}
)");
  EXPECT_EQ(ids_of(g), (std::vector<std::string>{"source1", "source2"}));
  EXPECT_EQ(g.nodes[0].seed, stage_seed(0, "source1"));
}

TEST(Matrix, OneValueInputTakesTheElementOfTheSameCombination) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
stages:
  src: {use: test.source}
  path: {use: test.shift, in: {in: src.out}, matrix: {tag: {"1": 1, "2": 2}}}
  # Paired by label: the values may differ.
  copy: {use: test.shift, in: {in: path.out}, matrix: {tag: {"1": 10, "2": 20}}}
  top: {use: test.add, in: {a: path_2.out, b: copy_1.out}}
)");
  EXPECT_EQ(inputs_of(g, "copy_1", 0), (std::vector<std::string>{"path_1.out"}));
  EXPECT_EQ(inputs_of(g, "copy_2", 0), (std::vector<std::string>{"path_2.out"}));
  EXPECT_EQ(g.find("copy_2")->params["tag"], 20);
  EXPECT_EQ(inputs_of(g, "top", 0), (std::vector<std::string>{"path_2.out"})) << "an element is a stage like any other";
  EXPECT_EQ(inputs_of(g, "top", 1), (std::vector<std::string>{"copy_1.out"}));
}

TEST(Matrix, PairingOnTheProducersAxesInAnyOrder) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
stages:
  src: {use: test.source}
  path: {use: test.shift, in: {in: src.out}, matrix: {tag: {"1": 1, "2": 2}}}
  # More axes than the producer: matched on the one they share.
  wide: {use: test.shift, in: {in: path.out}, matrix: {by: {lo: 0, hi: 1}, tag: {"1": 1, "2": 2}}}
  # The same two axes in the other order.
  back: {use: test.shift, in: {in: wide.out}, matrix: {tag: {"1": 1, "2": 2}, by: {lo: 0, hi: 1}}}
)");
  EXPECT_EQ(inputs_of(g, "wide_hi_1", 0), (std::vector<std::string>{"path_1.out"}));
  EXPECT_EQ(inputs_of(g, "wide_lo_2", 0), (std::vector<std::string>{"path_2.out"}));
  EXPECT_EQ(inputs_of(g, "back_2_lo", 0), (std::vector<std::string>{"wide_lo_2.out"}));
  EXPECT_EQ(inputs_of(g, "back_1_hi", 0), (std::vector<std::string>{"wide_hi_1.out"}));
}

TEST(Matrix, PairingNeedsTheSameLabels) {
  const auto errors = errors_of(R"(pipeline: t
stages:
  src: {use: test.source}
  path: {use: test.shift, in: {in: src.out}, matrix: {tag: {"1": 1, "2": 2}}}
  copy: {use: test.shift, in: {in: path.out}, matrix: {tag: {"1": 1, "3": 3}}}
)");
  EXPECT_TRUE(has_error(errors, "test.yaml:5:36: error: input 'in' of matrix stage 'copy' takes one value, but 'path' is a matrix of 2 "
                                "stages (path[tag: 1, 2])"));
  EXPECT_EQ(errors.size(), 1u) << "once for the matrix stage, not for each element";
}

TEST(Matrix, AxisOverAnInput) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
stages:
  x: {use: test.source, with: {n: 2}}
  y: {use: test.source, with: {n: 2}}
  twice: {use: test.add, in: {b: x.out}, matrix: {a: {x: x.out, y: y.out}}}
  stack: {use: test.concat, matrix: {parts: {xy: [x.out, y.out], yx: [y.out, x.out]}}}
)");
  EXPECT_EQ(inputs_of(g, "twice_y", 0), (std::vector<std::string>{"y.out"}));
  EXPECT_EQ(inputs_of(g, "twice_x", 1), (std::vector<std::string>{"x.out"}));
  EXPECT_EQ(inputs_of(g, "stack_yx", 0), (std::vector<std::string>{"y.out", "x.out"}));
}

TEST(Matrix, ErrorsNameTheirPlace) {
  const auto errors = errors_of(R"(pipeline: t
stages:
  a: {use: test.source, matrix: {size: [1, 2]}}
  b: {use: test.source, matrix: {n: []}}
  c: {use: test.source, matrix: {n: {"x/y": 1}}}
  d: {use: test.source, matrix: {offset: [0.5]}}
  e: {use: test.params, matrix: {count: {big: 500}, mode: [fast, exact]}}
  f: {use: test.source, with: {n: 2}, matrix: {n: [1]}}
  g: {use: test.source, matrix: {n: {"1": 1}}, ids: "gee"}
  h: {use: test.add, in: {a: i.out, b: i.out}}
  i: {use: test.source, matrix: {n: {"1": 1}}}
  i_1: {use: test.source}
  j: {use: test.source, ids: "j{n}"}
  k: {use: test.source, matrix: {n: {"1": 1, "1": 2}}}
)");
  EXPECT_TRUE(has_error(errors, "test.yaml:3:34: error: matrix axis 'size' of stage 'a': stage type 'test.source' has no parameter or "
                                "input 'size'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:4:37: error: matrix axis 'n' is empty"));
  EXPECT_TRUE(has_error(errors, "test.yaml:5:38: error: label 'x/y' of matrix axis 'n' contains '/'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:6:43: error: value '0.5' of matrix axis 'offset' cannot be its own label: it contains '.'"));
  // The parameter's own validation, at the value, once however many combinations share it.
  EXPECT_TRUE(has_error(errors, "test.yaml:7:47: error: parameter 'count' (int): 500 is above the maximum 100"));
  EXPECT_EQ(std::count_if(errors.begin(), errors.end(), [](const std::string& e) { return e.find("500 is above") != std::string::npos; }),
            1);
  EXPECT_TRUE(has_error(errors, "test.yaml:8:48: error: parameter 'n' of stage 'f' is set both under 'with:' and by its matrix"));
  EXPECT_TRUE(has_error(errors, "test.yaml:9:53: error: ids pattern 'gee' of stage 'g' must name axis 'n' once as {n}, not 0 times"));
  EXPECT_TRUE(has_error(errors, "test.yaml:10:30: error: input 'a' of stage 'h' takes one value, but 'i' is a matrix of 1 stage (i[n: 1])"));
  EXPECT_TRUE(has_error(errors, "test.yaml:12:3: error: the id 'i_1' of stage 'i_1' is taken by an element of matrix stage 'i'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:13:30: error: 'ids' names the elements of a matrix, but stage 'j' has no 'matrix:'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:14:46: error: duplicate label '1' (first defined at test.yaml:14:38)"));
}

TEST(Matrix, ExtendsOverridesEveryElementReplacesAxesAndDeletesAll) {
  pipe_test::TempDir dir;
  io::write_file_atomic(dir / "base.yaml", R"(pipeline: base
stages:
  src: {use: test.source, matrix: {n: {"1": 1, "2": 2}}}
  all: {use: test.concat, in: {parts: src.out}}
)");
  io::write_file_atomic(dir / "override.yaml", "extends: base.yaml\nstages:\n  src: {with: {offset: 2}}\n");
  io::write_file_atomic(dir / "axes.yaml", "extends: base.yaml\nstages:\n  src: {matrix: {n: {\"3\": 3}}}\n");
  io::write_file_atomic(dir / "plain.yaml", "extends: base.yaml\nstages:\n  src: {matrix: ~, with: {n: 4}}\n");
  io::write_file_atomic(dir / "deleted.yaml",
                        "extends: base.yaml\nstages:\n  src: ~\n  one: {use: test.source}\n  all: {in: {parts: [one.out]}}\n");
  auto registry = pipe_test::make_test_registry();
  auto build = [&](const char* file) {
    Diagnostics d;
    PipelineDecl decl = load_pipeline(dir / file, d);
    EXPECT_TRUE(d.empty()) << d.str();
    return build_graph(decl, *registry);
  };
  const Graph overridden = build("override.yaml");
  EXPECT_EQ(overridden.find("src_1")->params["offset"], 2.0);
  EXPECT_EQ(overridden.find("src_2")->params["offset"], 2.0);
  EXPECT_EQ(overridden.find("src_2")->params["n"], 2);
  const Graph axes = build("axes.yaml");
  EXPECT_EQ(ids_of(axes), (std::vector<std::string>{"src_3", "all"}));
  const Graph plain = build("plain.yaml");
  EXPECT_EQ(ids_of(plain), (std::vector<std::string>{"src", "all"}));
  EXPECT_EQ(inputs_of(plain, "all", 0), (std::vector<std::string>{"src.out"}));
  const Graph deleted = build("deleted.yaml");
  EXPECT_EQ(ids_of(deleted), (std::vector<std::string>{"one", "all"}));

  // An element is changed through its matrix stage, and the message says so.
  io::write_file_atomic(dir / "element.yaml", "extends: base.yaml\nstages:\n  src_1: {with: {offset: 2}}\n  src_2: ~\n");
  Diagnostics d;
  load_pipeline(dir / "element.yaml", d);
  EXPECT_NE(d.str().find("element.yaml:3:3: error: stage 'src_1' is an element of matrix stage 'src' of a parent graph: change or "
                         "remove 'src' (every element), or its matrix"),
            std::string::npos)
      << d.str();
  EXPECT_NE(d.str().find("element.yaml:4:3: error: stage 'src_2' is an element of matrix stage 'src'"), std::string::npos) << d.str();
}

TEST(Matrix, SetOverridesEveryElementOrOne) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, "pipeline: t\nstages:\n  src: {use: test.source, matrix: {n: [1, 2]}}\n", {"src.offset=3"});
  EXPECT_EQ(g.find("src_1")->params["offset"], 3.0);
  EXPECT_EQ(g.find("src_2")->params["offset"], 3.0);
  // One element by its id, even over the matrix's own axis; the others keep the stage's value.
  const Graph one =
      graph_from_text(*registry, "pipeline: t\nstages:\n  src: {use: test.source, with: {offset: 1}, matrix: {n: [1, 2]}}\n",
                      {"src_1.offset=3", "src_2.n=5"});
  EXPECT_EQ(one.find("src_1")->params["offset"], 3.0);
  EXPECT_EQ(one.find("src_2")->params["offset"], 1.0);
  EXPECT_EQ(one.find("src_2")->params["n"], 5);
}

TEST(Matrix, SeedAxisSeedsEachElementAsAGraphWithThatSeed) {
  auto registry = pipe_test::make_test_registry();
  const Graph g = graph_from_text(*registry, R"(pipeline: t
seed: 100
stages:
  s: {use: test.source, matrix: {seed: [1, 2]}}
  plain: {use: test.source}
)");
  EXPECT_EQ(ids_of(g), (std::vector<std::string>{"s_1", "s_2", "plain"}));
  EXPECT_EQ(g.find("s_2")->seed, stage_seed(2, "s_2"));
  EXPECT_EQ(g.find("plain")->seed, stage_seed(100, "plain")) << "the other stages keep the graph's seed";
  EXPECT_EQ(g.resolved()["stages"]["s_2"]["graph_seed"], 2);
  EXPECT_FALSE(g.resolved()["stages"]["plain"].contains("graph_seed"));
  // s_1 draws what a stage s_1 draws in a graph whose seed is 1.
  const Graph one = graph_from_text(*registry, "pipeline: t\nseed: 1\nstages:\n  s_1: {use: test.source}\n");
  pipe_test::TempDir dir;
  RunOptions no_cache;
  no_cache.use_cache = false;
  const RunReport swept = pipe_test::run_quietly(g, *registry, dir.path(), no_cache);
  const RunReport alone = pipe_test::run_quietly(one, *registry, dir.path(), no_cache);
  EXPECT_EQ(io::read_file(swept.run_dir / "outputs/s_1/out.npy"), io::read_file(alone.run_dir / "outputs/s_1/out.npy"));
  EXPECT_NE(io::read_file(swept.run_dir / "outputs/s_1/out.npy"), io::read_file(swept.run_dir / "outputs/s_2/out.npy"));

  const auto errors = errors_of("pipeline: t\nstages:\n  e: {use: test.source, matrix: {seed: [x, -1]}}\n");
  EXPECT_TRUE(has_error(errors, "test.yaml:3:41: error: matrix axis 'seed' of stage 'e' takes non-negative integers, not 'x'"));
  EXPECT_TRUE(has_error(errors, "test.yaml:3:44: error: matrix axis 'seed' of stage 'e' takes non-negative integers, not '-1'"));
}
