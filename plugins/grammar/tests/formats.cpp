// The file formats: exact round trips of the shared files, conversions, and errors on bad input.
#include <pipe_grammar/dot_format.h>
#include <pipe_grammar/jaog_format.h>
#include <pipe_grammar/pcfg_format.h>

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <test_env.h>

#include <set>

namespace pg = pipeline::grammar;

namespace {

std::filesystem::path grammar_dir() { return pipe_test::openbottle_dir() / "grammar"; }

// Expects parsing to fail with a message containing every fragment.
template <class F>
void expect_error(F&& parse, std::initializer_list<const char*> fragments) {
  std::string message;
  try {
    parse();
  } catch (const pipeline::Error& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "no error";
  for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message;
}

}  // namespace

TEST(GrammarJaogFile, SharedFileRoundTripsExactly) {
  const std::string text = pipeline::io::read_file(grammar_dir() / "grammar.txt");
  const pipeline::AndOrGrammar g = pg::parse_jaog_grammar(text, "grammar.txt");
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::Terminal), 12u);
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::And), 14u);
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::Or), 29u);
  EXPECT_EQ(g.start, 54);
  EXPECT_EQ(g.nodes[12].children, (std::vector<int>{26, 27}));
  EXPECT_EQ(g.nodes[54].counts, (std::vector<double>{12, 1, 53}));
  EXPECT_EQ(pg::format_jaog_grammar(g), text);
}

TEST(GrammarJaogFile, SentenceLevelNodesKeepTemporalOrder) {
  // Children listed by id (4 5 4) with relations giving the order 5 4 4? No: <1,0> then <0,2>.
  const std::string text =
      "Terminal# 2\nAndNode# 2\nOrNode# 2\nStartSymbol 5\naog.app.sequence.FollowingRelation\n"
      "aog.app.sequence.SequenceCombiner\nTerminals\n0\ta\n1\tb\nAndNodes\n2\t[0 0 1 ][<1,0>:() <2,1>:() ][]\n"
      "3\t[4 4 ][<0,1>:() ][]\nOrNodes\n4\t[0 ] [2.0 ]\n5\t[2 3 ] [1.0 1.0 ]\n";
  const pipeline::AndOrGrammar g = pg::parse_jaog_grammar(text, "t");
  // b follows the second a, the first a follows b: order a(1) b ... read as chain 2 -> 1 -> 0.
  EXPECT_EQ(g.nodes[2].children, (std::vector<int>{1, 0, 0}));
  EXPECT_EQ(pg::parse_jaog_grammar(pg::format_jaog_grammar(g), "t2").nodes[2].children, g.nodes[2].children);
}

TEST(GrammarJaogFile, JavaDoubles) {
  EXPECT_EQ(pg::java_double(64), "64.0");
  EXPECT_EQ(pg::java_double(0.5), "0.5");
  EXPECT_EQ(pg::java_double(1e-4), "1.0E-4");
  EXPECT_EQ(pg::java_double(12345678), "1.2345678E7");
  EXPECT_EQ(pg::java_double(0.1 + 0.2), "0.30000000000000004");
}

TEST(GrammarJaogFile, MalformedFilesNameLineAndExpectation) {
  const std::string good = pipeline::io::read_file(grammar_dir() / "grammar.txt");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  expect_error([&] { pg::parse_jaog_grammar(with("AndNode# 14", "AndNodes 14"), "g.txt"); },
               {"g.txt", "line 2", "AndNode#"});
  expect_error([&] { pg::parse_jaog_grammar(with("13\t[28 29 ]", "13\t[28 99 ]"), "g.txt"); },
               {"g.txt", "line 22", "node ids 0..54"});
  expect_error([&] { pg::parse_jaog_grammar(with("26\t[3 ] [64.0 ]", "26\t[3 ] [64.0 1.0 ]"), "g.txt"); },
               {"line 36", "1 children but 2 counts"});
  expect_error([&] { pg::parse_jaog_grammar(with("27\t[6 ]", "28\t[6 ]"), "g.txt"); },
               {"line 37", "id 27"});
  expect_error([&] { pg::parse_jaog_grammar(with("[<0,1>:() ]", "[<0,7>:() ]"), "g.txt"); },
               {"line 21", "outside 0..1"});
  expect_error([&] { pg::parse_jaog_grammar(with("[36.0 29.0 ]", "[36.0 x ]"), "g.txt"); },
               {"line 42", "non-negative count"});
  expect_error([&] { pg::parse_jaog_grammar(good.substr(0, good.rfind("54\t")), "g.txt"); },
               {"g.txt", "line 64", "the file ends, expected Or node 54"});
}

// fuzz_jaog_grammar: a header count was trusted to size the node table before any node was read
// ("OrNode# 7888884" took over 10 s; counts near LONG_MAX overflowed their sum).
TEST(GrammarJaogFile, CountsBeyondTheFileAreRefusedBeforeAllocating) {
  const std::string head = "Terminal# 2\nAndNode# 2\nOrNode# ";
  const std::string tail =
      "\nStartSymbol 5\naog.app.sequence.FollowingRelation\naog.app.sequence.SequenceCombiner\nTerminals\n0\ta\n1\tb\n"
      "AndNodes\n2\t[ 00n0 ]\n";
  expect_error([&] { pg::parse_jaog_grammar(head + "7888884" + tail, "g.txt"); },
               {"g.txt", "line 4", "7888884 Or nodes, but only"});
  expect_error([&] { pg::parse_jaog_grammar(head + "9223372036854775807" + tail, "g.txt"); }, {"g.txt", "but only"});
}

TEST(GrammarJaogCorpus, SharedCorpusReadsAndRoundTrips) {
  const std::string text = pipeline::io::read_file(grammar_dir() / "sentences.txt");
  const pipeline::Corpus c = pg::parse_jaog_corpus(text, "sentences.txt");
  ASSERT_EQ(c.symbols.size(), 12u);
  ASSERT_EQ(c.sentences.size(), 65u);
  EXPECT_EQ(c.sentences[0], (std::vector<int>{0, 3, 6, 5, 1, 3, 6, 9}));
  const std::string written = pg::format_jaog_corpus(c);
  const pipeline::Corpus again = pg::parse_jaog_corpus(written, "written");
  EXPECT_EQ(again.sentences, c.sentences);
  EXPECT_EQ(again.symbols, c.symbols);
  // The shared file differs from ours only in the last line's trailing space and line break.
  EXPECT_EQ(written, text + " \n");
}

TEST(GrammarJaogCorpus, MappingGivesActionNames) {
  pipeline::Corpus c = pg::read_jaog_corpus(grammar_dir() / "sentences.txt");
  pg::rename_symbols(c, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  EXPECT_EQ(c.words(0).front(), "approach");
  EXPECT_EQ(c.symbols[11], "unpinch");
}

TEST(GrammarJaogCorpus, MalformedCorpusNamesLine) {
  const std::string head = "3\na\nb\nc\n\n2\n";
  expect_error([&] { pg::parse_jaog_corpus(head + "0 [0 0] 1 [1 1]\n0 [0 0] 5 [1 1]\n", "s.txt"); },
               {"s.txt", "line 8", "index 5 is not in 0..2"});
  expect_error([&] { pg::parse_jaog_corpus(head + "0 [0 0] 1 [2 2]\n0 [0 0]\n", "s.txt"); },
               {"line 7", "does not follow"});
  expect_error([&] { pg::parse_jaog_corpus(head + "0 [0 0] 1 [1 1]\n", "s.txt"); }, {"line 8", "sentence 2 of 2"});
  expect_error([&] { pg::parse_jaog_corpus("3\na\nb\nc\n2\n", "s.txt"); }, {"line 5", "blank line"});
  expect_error([&] { pg::parse_jaog_corpus(head + "0 [0 0] 1 [1\n0 [0 0]\n", "s.txt"); },
               {"line 7", "index [start end]"});
}

TEST(GrammarPcfg, SharedFileRoundTripsExactly) {
  const std::string text = pipeline::io::read_file(grammar_dir() / "earley_parser_input.txt");
  const pipeline::AndOrGrammar g = pg::parse_pcfg(text, "earley_parser_input.txt");
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::And), 12u);
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::Or), 25u);
  // grasp_left and ungrasp_left never occur in it.
  EXPECT_EQ(g.count(pipeline::GrammarNodeKind::Terminal), 10u);
  EXPECT_EQ(g.display_name(g.start), "root_48");
  EXPECT_EQ(pg::format_pcfg(g), text);
}

TEST(GrammarPcfg, JaogGrammarConvertsAndBack) {
  const pipeline::AndOrGrammar g = pg::read_jaog_grammar(grammar_dir() / "grammar.txt");
  const pipeline::AndOrGrammar back = pg::parse_pcfg(pg::format_pcfg(g), "converted");
  ASSERT_EQ(back.count(pipeline::GrammarNodeKind::And), 14u);
  ASSERT_EQ(back.count(pipeline::GrammarNodeKind::Or), 29u);
  // Same structure and normalised counts, node for node by name.
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (g.nodes[i].is_terminal()) continue;
    const std::string name = (static_cast<int>(i) == g.start ? "root_" : "node_") + std::to_string(i);
    int j = -1;
    for (size_t k = 0; k < back.nodes.size(); ++k)
      if (back.nodes[k].name == name) j = static_cast<int>(k);
    ASSERT_GE(j, 0) << name;
    const pipeline::GrammarNode& b = back.nodes[static_cast<size_t>(j)];
    ASSERT_EQ(b.kind, g.nodes[i].kind) << name;
    ASSERT_EQ(b.children.size(), g.nodes[i].children.size());
    for (size_t c = 0; c < b.children.size(); ++c) {
      EXPECT_EQ(back.display_name(b.children[c]), g.nodes[static_cast<size_t>(g.nodes[i].children[c])].is_terminal()
                                                      ? g.nodes[static_cast<size_t>(g.nodes[i].children[c])].name
                                                      : "node_" + std::to_string(g.nodes[i].children[c]));
      if (b.is_or()) {
        EXPECT_NEAR(back.branch_probability(j, c), g.branch_probability(static_cast<int>(i), c), 1e-11);
      }
    }
  }
}

TEST(GrammarPcfg, MalformedRulesNameLine) {
  expect_error([&] { pg::parse_pcfg("S -> A 'b' [1.0]\nA -> 'a' [0.5\n", "p.txt"); }, {"p.txt", "line 2", "[p]"});
  expect_error([&] { pg::parse_pcfg("S -> A 'b' [1.0]\n", "p.txt"); }, {"line 1", "'A' is used but has no rule"});
  expect_error([&] { pg::parse_pcfg("S => 'a' [1.0]\n", "p.txt"); }, {"line 1", "lhs -> rhs"});
  expect_error([&] { pg::parse_pcfg("S -> 'a' [-1.0]\n", "p.txt"); }, {"line 1", "negative"});
  expect_error([&] { pg::parse_pcfg("", "p.txt"); }, {"p.txt", "no rules"});
}

TEST(GrammarPcfg, NltkAlternativesAndMultiWordTerminals) {
  const pipeline::AndOrGrammar g =
      pg::parse_pcfg("S -> 'pick up' B [0.25] | \"c\" [0.75]\nB -> 'put it down' [1.0]\n", "nltk.txt");
  ASSERT_TRUE(g.nodes[static_cast<size_t>(g.start)].is_or());
  EXPECT_GE(g.terminal("pick up"), 0);
  EXPECT_GE(g.terminal("put it down"), 0);
  EXPECT_GE(g.terminal("c"), 0);
  EXPECT_DOUBLE_EQ(g.branch_probability(g.start, 0), 0.25);
  EXPECT_DOUBLE_EQ(g.branch_probability(g.start, 1), 0.75);
  // Written back with the terminals quoted whole, it reads as the same grammar.
  const pipeline::AndOrGrammar back = pg::parse_pcfg(pg::format_pcfg(g), "back");
  EXPECT_EQ(pg::format_pcfg(back), pg::format_pcfg(g));
  EXPECT_GE(back.terminal("put it down"), 0);
}

TEST(GrammarPcfg, RulesThatDoNotSumToOneAreRefusedUnlessNormalising) {
  expect_error([&] { pg::parse_pcfg("S -> 'a' [0.5]\nS -> 'b' [0.3]\n", "p.txt"); }, {"p.txt", "line 1", "'S'", "0.8"});
  // A lone rule of p < 1 is not silently read as p = 1.
  expect_error([&] { pg::parse_pcfg("S -> 'a' 'b' [0.5]\n", "p.txt"); }, {"line 1", "0.5"});
  expect_error([&] { pg::parse_pcfg("S -> 'a' B [1.0]\nB -> 'x' [0.4] | 'y' [0.4]\n", "p.txt"); }, {"line 2", "'B'"});
  pg::PcfgReadOptions normalise;
  normalise.normalise = true;
  const pipeline::AndOrGrammar g = pg::parse_pcfg("S -> 'a' [0.5]\nS -> 'b' [0.3]\n", "p.txt", normalise);
  EXPECT_DOUBLE_EQ(g.branch_probability(g.start, 0), 0.625);
  // Alternatives without their probability, and a dangling '|', are named as such.
  expect_error([&] { pg::parse_pcfg("S -> 'a' | 'b'\n", "p.txt"); }, {"line 1", "[p]"});
  expect_error([&] { pg::parse_pcfg("S -> 'a' [1.0] |\n", "p.txt"); }, {"line 1", "ends with '|'"});
  expect_error([&] { pg::parse_pcfg("S -> 'a b [1.0]\n", "p.txt"); }, {"line 1", "unbalanced quotes"});
}

TEST(GrammarDot, AndChildrenInOrderAndOrProbabilities) {
  const pipeline::AndOrGrammar g = pg::parse_pcfg("S -> A 'c' [1.0]\nA -> 'a' [0.25]\nA -> 'b' [0.75]\n", "p");
  const std::string dot = pg::format_dot(g);
  // The And node S lists A (label 1) before c (label 2).
  const size_t first = dot.find("n0 -> n1 [label=\"1\"]");
  const size_t second = dot.find("n0 -> n2 [label=\"2\"]");
  ASSERT_NE(first, std::string::npos) << dot;
  ASSERT_NE(second, std::string::npos) << dot;
  EXPECT_LT(first, second);
  EXPECT_NE(dot.find("label=\"0.75\""), std::string::npos);
  EXPECT_NE(dot.find("ordering=out"), std::string::npos);
}

// Issue 19, item 5: And nodes of three and four children (ADIOS's patterns) through every format.
TEST(GrammarFormats, NaryAndNodesRoundTrip) {
  const char* text =
      "S -> P [0.7]\nS -> 'e' A 'e' 'd' [0.3]\nP -> A 'x' B [1.0]\nA -> 'a' [0.4]\nA -> 'b' [0.6]\n"
      "B -> 'c' [0.5]\nB -> P [0.2]\nB -> 'd' [0.3]\n";
  const pipeline::AndOrGrammar g = pg::parse_pcfg(text, "p");
  // The And nodes' children as symbols, in temporal order: Or children by their branches' symbols.
  auto and_nodes = [](const pipeline::AndOrGrammar& h) {
    std::multiset<std::string> out;
    for (const auto& n : h.nodes) {
      if (!n.is_and()) continue;
      std::string s;
      for (int c : n.children) {
        const auto& child = h.nodes[static_cast<size_t>(c)];
        s += "(";
        if (child.is_terminal()) s += child.name;
        for (int b : child.is_or() ? child.children : std::vector<int>{})
          s += h.nodes[static_cast<size_t>(b)].is_terminal() ? h.nodes[static_cast<size_t>(b)].name + " " : "N ";
        s += ")";
      }
      out.insert(s);
    }
    return out;
  };
  const std::multiset<std::string> expected{"(a b )(x)(c N d )", "(e)(a b )(e)(d)"};
  EXPECT_EQ(and_nodes(g), expected);
  // PCFG: written and read back, the same text.
  const std::string pcfg = pg::format_pcfg(g);
  EXPECT_NE(pcfg.find("P -> A 'x' B [1.0]"), std::string::npos) << pcfg;
  EXPECT_EQ(pg::format_pcfg(pg::parse_pcfg(pcfg, "again")), pcfg);
  // jAOG: the children keep their temporal order (the 4-ary node is sentence level, ordered by its
  // relation chain; the 3-ary one lists them in order).
  const pipeline::AndOrGrammar j = pg::parse_jaog_grammar(pg::format_jaog_grammar(g), "j");
  EXPECT_EQ(and_nodes(j), expected);
  EXPECT_EQ(pg::format_jaog_grammar(j), pg::format_jaog_grammar(g));
  // DOT: three numbered edges from the 3-ary node, in order.
  const std::string dot = pg::format_dot(g);
  int p = -1;
  for (size_t i = 0; i < g.nodes.size(); ++i)
    if (g.nodes[i].name == "P") p = static_cast<int>(i);
  ASSERT_GE(p, 0);
  for (int k = 0; k < 3; ++k) {
    const std::string edge = fmt::format("n{} -> n{} [label=\"{}\"]", p, g.nodes[static_cast<size_t>(p)].children[static_cast<size_t>(k)], k + 1);
    EXPECT_NE(dot.find(edge), std::string::npos) << edge << "\n" << dot;
  }
}
