// The Tu et al. learner against the worked examples of the learning notes, determinism, and the
// acceptance criteria on the shared corpus.
#include <pipe_grammar/cross_validation.h>
#include <pipe_grammar/earley.h>
#include <pipe_grammar/jaog_format.h>
#include <pipe_grammar/pcfg_format.h>
#include <pipe_grammar/scores.h>
#include <pipe_grammar/span_chart.h>
#include <pipe_grammar/top_down_term.h>
#include <pipe_grammar/tu_learner.h>
#include <pipe_grammar/adios_learner.h>

#include <gtest/gtest.h>
#include <test_env.h>

#include <cmath>

namespace pg = pipeline::grammar;

namespace {

pipeline::Corpus corpus_of(const std::vector<std::string>& sentences) {
  pipeline::Corpus c;
  for (const std::string& line : sentences) {
    std::vector<int> s;
    size_t i = 0;
    while (i < line.size()) {
      size_t j = line.find(' ', i);
      if (j == std::string::npos) j = line.size();
      const std::string w = line.substr(i, j - i);
      int id = c.symbol(w);
      if (id < 0) {
        id = static_cast<int>(c.symbols.size());
        c.symbols.push_back(w);
      }
      s.push_back(id);
      i = j + 1;
    }
    c.sentences.push_back(s);
  }
  return c;
}

std::filesystem::path grammar_dir() { return pipe_test::openbottle_dir() / "grammar"; }

pipeline::Corpus shared_corpus() { return pg::read_jaog_corpus(grammar_dir() / "sentences.txt"); }

}  // namespace

TEST(GrammarTuLearner, WorkedExampleOfTheNotes) {
  // Notes, section 12: total gain 6, X = A B with A = a | Y, B = b | c, Y = d d.
  const pipeline::Corpus c = corpus_of({"a b", "a c", "a b", "a c", "d d b", "d d c"});
  const pg::TuLearnerResult r = pg::learn_tu(c);
  EXPECT_NEAR(r.total_gain, 6.0, 1e-9);
  EXPECT_EQ(r.fragments, 2);
  EXPECT_EQ(r.attachments, 1);
  // jAOG's file for this corpus, up to the (here id-ordered) Or children.
  EXPECT_EQ(pg::format_jaog_grammar(r.grammar),
            "Terminal# 4\nAndNode# 2\nOrNode# 5\nStartSymbol 10\naog.app.sequence.FollowingRelation\n"
            "aog.app.sequence.SequenceCombiner\nTerminals\n0\ta\n1\tb\n2\tc\n3\td\nAndNodes\n4\t[6 7 ][<0,1>:() ][]\n"
            "5\t[8 9 ][<0,1>:() ][]\nOrNodes\n6\t[0 5 ] [4.0 2.0 ]\n7\t[1 2 ] [3.0 3.0 ]\n8\t[3 ] [2.0 ]\n"
            "9\t[3 ] [2.0 ]\n10\t[4 ] [6.0 ]\n");
  const pg::GrammarScores learned = pg::score_grammar(r.grammar, c);
  const pg::GrammarScores trivial = pg::score_grammar(pg::memorising_grammar(c), c);
  EXPECT_NEAR(trivial.score_a, -26.978, 1e-3);
  EXPECT_NEAR(learned.score_a, -20.978, 1e-3);
  EXPECT_NEAR(learned.score_b - trivial.score_b, r.total_gain, 1e-9);
}

TEST(GrammarTuLearner, GainsAddUpToScoreB) {
  // Notes, section 9.2: corpora where jAOG's total equals Score_B(G) - Score_B(G0).
  for (const auto& [sentences, total] :
       std::vector<std::pair<std::vector<std::string>, double>>{{{"a b d", "a c d", "a b d", "a c d", "d a b", "d a c"}, 11.0},
                                                                {{"a b d", "a c d", "a b d", "a c d", "a b c d"}, 7.9075}}) {
    const pipeline::Corpus c = corpus_of(sentences);
    const pg::TuLearnerResult r = pg::learn_tu(c);
    const double gain = pg::score_grammar(r.grammar, c).score_b - pg::score_grammar(pg::memorising_grammar(c), c).score_b;
    EXPECT_NEAR(gain, total, 1e-4);
  }
}

TEST(GrammarTuLearner, RecursionFromAttachmentParses) {
  // Notes, section 11: N -> (a | N) b arises from these sentences.
  const pipeline::Corpus c = corpus_of({"a b", "a b b", "a b b b", "a b", "a b b", "c a b b"});
  const pg::TuLearnerResult r = pg::learn_tu(c);
  const pg::GrammarRules rules(r.grammar);
  for (size_t s = 0; s < c.sentences.size(); ++s)
    EXPECT_GT(pg::inside_log_probability(rules, rules.encode(c.words(s))), -INFINITY) << s;
  // The grammar generalises: a b b b b was never seen.
  EXPECT_GT(pg::inside_log_probability(rules, rules.encode({"a", "b", "b", "b", "b"})), -INFINITY);
}

TEST(GrammarTuLearner, ScoresBothOrders) {
  // After X = a (b | c), "X d" (gain 4) and "d X" (gain 1) are different fragments; jAOG
  // conflates them and often learns "d X" first. We learn the better one first.
  const pipeline::Corpus c = corpus_of({"a b d", "a c d", "a b d", "a c d", "d a b", "d a c"});
  const pg::TuLearnerResult r = pg::learn_tu(c);
  ASSERT_GE(r.trace.size(), 2u);
  EXPECT_NE(r.trace[1].find("(And") , std::string::npos) << r.trace[1];
  EXPECT_NE(r.trace[1].find("x (d)"), std::string::npos) << r.trace[1];
  EXPECT_NEAR(r.total_gain, 11.0, 1e-9);
}

TEST(GrammarTuLearner, DeterministicOnTheSharedCorpus) {
  const pipeline::Corpus c = shared_corpus();
  const std::string first = pg::format_jaog_grammar(pg::learn_tu(c).grammar);
  const std::string second = pg::format_jaog_grammar(pg::learn_tu(c).grammar);
  EXPECT_EQ(first, second);
}

TEST(GrammarTuLearner, RestartsAreDeterministicForASeedAndNeverWorse) {
  const pipeline::Corpus c = shared_corpus();
  pg::TuLearnerOptions options;
  options.discrepancy_choices = 0;
  const double searched = pg::score_grammar(pg::learn_tu(c, options).grammar, c).score_a;
  options.restarts = 8;
  options.seed = 7;
  const pg::TuLearnerResult first = pg::learn_tu(c, options);
  EXPECT_EQ(pg::format_jaog_grammar(first.grammar), pg::format_jaog_grammar(pg::learn_tu(c, options).grammar));
  EXPECT_GE(pg::score_grammar(first.grammar, c).score_a, searched);
}

// p(next | prefix) of a grammar, through the planner's top-down term.
double next_probability(const pipeline::AndOrGrammar& g, const std::vector<std::string>& prefix, const std::string& next) {
  const auto d = pg::make_top_down_term(g)->next(prefix);
  const auto it = d.probabilities.find(next);
  return it == d.probabilities.end() ? 0.0 : it->second;
}

TEST(GrammarTuLearner, PosteriorKeepsASentenceInitialSymbolOutOfAMedialClass) {
  // 24 copies of "a x y b x y c" and 10 of "a c": p(x | a) = 24/34. After X = x y, jAOG's gain
  // takes (a | b) X (or its mirror X (b | c), an exact tie): 24 ln 4 = 33.3 nats of likelihood for
  // 48 reduced tokens at alpha dl2 = 1.5 each, because its size counts the reduced corpus per
  // sentence token (Score_B). The grammar it outputs shares one sentence node between the 24
  // copies, and under the papers' posterior (eq. 6, ||G|| of that grammar: Score_A) the class
  // costs 36 and saves nothing. The search compares the grammars it visits by that posterior.
  std::vector<std::string> sentences(24, "a x y b x y c");
  sentences.insert(sentences.end(), 10, "a c");
  const pipeline::Corpus c = corpus_of(sentences);
  pg::TuLearnerOptions jaog;  // jAOG's own search: beam 1, no discrepancy search
  const pg::TuLearnerResult greedy = pg::learn_tu(c, jaog);
  pg::TuLearnerOptions search;
  search.beam_size = 8;
  search.discrepancy_choices = 3;
  const pg::TuLearnerResult searched = pg::learn_tu(c, search);

  EXPECT_LT(next_probability(greedy.grammar, {"a"}, "x"), 0.6);  // 12/22: b-initial sentences
  EXPECT_NEAR(next_probability(searched.grammar, {"a"}, "x"), 24.0 / 34.0, 1e-9);
  EXPECT_NEAR(next_probability(searched.grammar, {"a"}, "c"), 10.0 / 34.0, 1e-9);
  const pg::GrammarScores g = pg::score_grammar(greedy.grammar, c), s = pg::score_grammar(searched.grammar, c);
  const pg::GrammarScores m = pg::score_grammar(pg::memorising_grammar(c), c);
  EXPECT_GT(g.score_b, s.score_b);  // the per-token size rewards the class
  EXPECT_GT(s.score_a, g.score_a + 30);
  // x y occurs in one distinct sentence only, so no fragment pays for its own nodes here: the
  // grammar of highest posterior is the corpus' own distribution.
  EXPECT_NEAR(s.score_a, m.score_a, 1e-9);
  EXPECT_NEAR(s.log_likelihood, m.log_likelihood, 1e-9);
}

TEST(GrammarTuLearner, SearchGivesTheDemonstrationsFirstActions) {
  // The shared corpus: after `approach`, 29 demonstrations grasp_right, 24 push, 12 pinch. jAOG's
  // search learns (approach | move) before the push block (round 9, the per-token prior again)
  // and gives push 0.226; the search's grammar, of highest posterior, keeps the frequencies.
  pipeline::Corpus c = shared_corpus();
  pg::rename_symbols(c, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  pg::TuLearnerOptions options;  // grammar.induce's defaults
  options.beam_size = 8;
  options.discrepancy_choices = 3;
  const pg::TuLearnerResult r = pg::learn_tu(c, options);
  EXPECT_NEAR(next_probability(r.grammar, {"approach"}, "grasp_right"), 29.0 / 65.0, 1e-9);
  EXPECT_NEAR(next_probability(r.grammar, {"approach"}, "push"), 24.0 / 65.0, 1e-9);
  EXPECT_NEAR(next_probability(r.grammar, {"approach"}, "pinch"), 12.0 / 65.0, 1e-9);
  EXPECT_LT(next_probability(pg::learn_tu(c).grammar, {"approach"}, "push"), 0.25);
  EXPECT_GT(pg::score_grammar(r.grammar, c).score_a, pg::score_grammar(pg::memorising_grammar(c), c).score_a + 10);
}

TEST(GrammarTuLearner, SearchGeneralisesAtLeastAsFarAsTheGreedyPort) {
  // Five folds of the shared corpus (fold seed 1), each fold's grammar re-induced on the others.
  // Searching by Score_B, the search covered 64 held-out sentences against the greedy port's 65.
  pipeline::Corpus c = shared_corpus();
  pg::rename_symbols(c, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  const auto folds = pg::make_folds(c.sentences.size(), 5, 1);
  pg::TuLearnerOptions search;  // grammar.induce's defaults
  search.beam_size = 8;
  search.discrepancy_choices = 3;
  const pg::CrossValidation ours = pg::cross_validate(c, folds, [&](const pipeline::Corpus& t) { return pg::learn_tu(t, search).grammar; });
  const pg::CrossValidation greedy = pg::cross_validate(c, folds, [](const pipeline::Corpus& t) { return pg::learn_tu(t).grammar; });
  EXPECT_EQ(greedy.total.covered, 65u);
  EXPECT_GE(ours.total.covered, greedy.total.covered);
  EXPECT_GT(ours.total.mean_log_likelihood(), greedy.total.mean_log_likelihood() + 1.0);
}

TEST(GrammarTuLearner, DiscrepancySearchBeatsGreedyWithoutRandomness) {
  pipeline::Corpus c = shared_corpus();
  pg::rename_symbols(c, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  const double greedy = pg::score_grammar(pg::learn_tu(c).grammar, c).score_a;
  pg::TuLearnerOptions options;
  options.discrepancy_choices = 3;
  options.discrepancies = 1;  // the plugin's default; the compatibility pipelines try two departures
  const pg::TuLearnerResult first = pg::learn_tu(c, options);
  options.seed = 12345;  // no random numbers are drawn
  EXPECT_EQ(pg::format_jaog_grammar(first.grammar), pg::format_jaog_grammar(pg::learn_tu(c, options).grammar));
  const double searched = pg::score_grammar(first.grammar, c).score_a;
  EXPECT_GT(searched, greedy + 10);
  // Above both shared jAOG grammars and the memorising grammar on the papers' posterior.
  pipeline::AndOrGrammar jaog = pg::read_jaog_grammar(grammar_dir() / "grammar.txt");
  pg::rename_symbols(jaog, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  EXPECT_GT(searched, pg::score_grammar(jaog, c).score_a);
  EXPECT_GT(searched, pg::score_grammar(pg::read_pcfg(grammar_dir() / "earley_parser_input.txt"), c).score_a);
  EXPECT_GT(searched, pg::score_grammar(pg::memorising_grammar(c), c).score_a);
  // The path it reports leads to its grammar: one rank per fragment learned.
  ASSERT_FALSE(first.path.empty());
  EXPECT_EQ(first.path.size(), static_cast<size_t>(first.fragments));
}

TEST(GrammarTuLearner, SharedCorpusAcceptance) {
  pipeline::Corpus c = shared_corpus();
  pg::rename_symbols(c, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  pg::TuLearnerOptions options;  // beam 8 and 32 seeded restarts over the 3 best fragments
  options.beam_size = 8;
  options.restarts = 32;
  options.restart_choices = 3;
  options.seed = 1;
  const pg::TuLearnerResult r = pg::learn_tu(c, options);
  pipeline::AndOrGrammar jaog = pg::read_jaog_grammar(grammar_dir() / "grammar.txt");
  pg::rename_symbols(jaog, pg::read_symbol_mapping(grammar_dir() / "annotation_mapping.txt"), 1, "mapping");
  const pipeline::AndOrGrammar earley = pg::read_pcfg(grammar_dir() / "earley_parser_input.txt");
  const pipeline::AndOrGrammar trivial = pg::memorising_grammar(c);

  const pg::GrammarScores ours = pg::score_grammar(r.grammar, c);
  const pg::GrammarScores shared = pg::score_grammar(jaog, c);
  const pg::GrammarScores robot = pg::score_grammar(earley, c);
  const pg::GrammarScores memo = pg::score_grammar(trivial, c);
  EXPECT_EQ(ours.unparsed, 0u);
  EXPECT_EQ(shared.unparsed, 0u);
  EXPECT_EQ(robot.unparsed, 0u);
  // The search's objective, the papers' posterior (Score_A), above both shared jAOG grammars' and
  // the memorising grammar's, same code.
  EXPECT_GT(ours.score_a, shared.score_a);
  EXPECT_GT(ours.score_a, robot.score_a);
  EXPECT_GT(ours.score_a, memo.score_a);
  EXPECT_GT(ours.score_b, memo.score_b);
  // Not a memorising grammar: it learned fragments, and it generalises, putting probability on
  // sentences outside the corpus (less likelihood on the corpus than the memorising grammar).
  EXPECT_GT(r.fragments, 3);
  EXPECT_LT(ours.log_likelihood, memo.log_likelihood - 1.0);
  EXPECT_NEAR(ours.score_b - memo.score_b, r.total_gain, 0.05 * std::fabs(r.total_gain));
  for (const auto& [name, s] : std::vector<std::pair<std::string, pg::GrammarScores>>{
           {"ours", ours}, {"grammar.txt", shared}, {"earley_parser_input.txt", robot}, {"memorising", memo}})
    std::printf("%-24s Score_B %9.3f  Score_A %9.3f  lnL %9.3f  Viterbi lnL %9.3f  |G|_A %6.0f  |G|_B %6.0f\n", name.c_str(),
                s.score_b, s.score_a, s.log_likelihood, s.viterbi_log_likelihood, s.size_a, s.size_b);
}

TEST(GrammarAdios, LearnsPatternsAndClassesThatParseTheCorpus) {
  pipeline::Corpus c = shared_corpus();
  const pg::AdiosResult r = pg::learn_adios(c);
  EXPECT_GT(r.patterns + r.classes, 3);
  const pg::GrammarScores s = pg::score_grammar(r.grammar, c);
  EXPECT_EQ(s.unparsed, 0u);
  EXPECT_GT(s.score_b, pg::score_grammar(pg::memorising_grammar(c), c).score_b);
  std::printf("adios: %d patterns, %d classes, Score_B %.3f, Score_A %.3f\n", r.patterns, r.classes, s.score_b, s.score_a);
  // Deterministic.
  EXPECT_EQ(pg::format_jaog_grammar(pg::learn_adios(c).grammar), pg::format_jaog_grammar(r.grammar));
}

TEST(GrammarAdios, EquivalenceClassGeneralises) {
  const pipeline::Corpus c = corpus_of({"a b d", "a c d", "a b d", "a c d"});
  const pg::AdiosResult r = pg::learn_adios(c);
  EXPECT_EQ(r.classes, 1);
  const pg::GrammarRules rules(r.grammar);
  EXPECT_GT(pg::inside_log_probability(rules, rules.encode({"a", "c", "d"})), -INFINITY);
}
