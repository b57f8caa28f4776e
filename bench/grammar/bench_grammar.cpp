// The top-down planning term's cost: the next-action distribution after every prefix of all 65
// shared demonstrations, computed incrementally (one Earley pass per sentence, one scan per word).
// Goal: under 10 us per sentence on one core. Also the cost of inducing the grammar from the 65
// sentences with the beam and restarts, and, per corpus size, the time, Score_A and Score_B of the greedy
// port against the discrepancy search with one and two departures.
// Run: build/bench/bench_grammar
#include <pipe_grammar/earley.h>
#include <pipe_grammar/jaog_format.h>
#include <pipe_grammar/pcfg_format.h>
#include <pipe_grammar/scores.h>
#include <pipe_grammar/span_chart.h>
#include <pipe_grammar/tu_learner.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

namespace pg = pipeline::grammar;

namespace {

struct Data {
  std::shared_ptr<const pg::EarleyParser> parser;
  std::vector<std::vector<int>> sentences;
};

Data load(bool jaog) {
  const std::string dir = PIPE_GRAMMAR_DATA_DIR;
  pipeline::Corpus corpus = pg::read_jaog_corpus(dir + "/sentences.txt");
  pipeline::AndOrGrammar grammar;
  if (jaog) {
    grammar = pg::read_jaog_grammar(dir + "/grammar.txt");
  } else {
    grammar = pg::read_pcfg(dir + "/earley_parser_input.txt");
    pg::rename_symbols(corpus, pg::read_symbol_mapping(dir + "/annotation_mapping.txt"), 1, "mapping");
  }
  Data d;
  d.parser = std::make_shared<pg::EarleyParser>(std::make_shared<pg::GrammarRules>(grammar));
  for (size_t s = 0; s < corpus.sentences.size(); ++s) d.sentences.push_back(d.parser->rules().encode(corpus.words(s)));
  return d;
}

void all_prefixes(benchmark::State& state, bool jaog) {
  const Data d = load(jaog);
  pg::EarleyChart chart(d.parser);
  std::vector<double> next;
  double end = 0, checksum = 0;
  size_t words = 0;
  for (auto _ : state) {
    for (const std::vector<int>& sentence : d.sentences) {
      chart.reset();
      for (size_t k = 0;; ++k) {
        chart.next(next, end);
        checksum += end;
        if (k == sentence.size()) break;
        chart.scan(sentence[k]);
      }
      words += sentence.size();
    }
    benchmark::DoNotOptimize(checksum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.sentences.size()));
  // Seconds of CPU per sentence (the inverse of items_per_second).
  state.counters["per_sentence"] = benchmark::Counter(static_cast<double>(state.iterations() * d.sentences.size()),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["words_per_sentence"] = static_cast<double>(words) / static_cast<double>(state.iterations() * d.sentences.size());
}

void BM_NextActionAllPrefixes_EarleyInputGrammar(benchmark::State& state) { all_prefixes(state, false); }
void BM_NextActionAllPrefixes_JaogGrammar(benchmark::State& state) { all_prefixes(state, true); }

// For comparison: a complete-sentence parse over spans (what the Viterbi update costs).
void BM_ViterbiParse_EarleyInputGrammar(benchmark::State& state) {
  const Data d = load(false);
  double checksum = 0;
  for (auto _ : state)
    for (const std::vector<int>& sentence : d.sentences) checksum += pg::viterbi_parse(d.parser->rules(), sentence)->log_probability;
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * d.sentences.size()));
}

// Induction on the shared corpus; the argument is the number of restarts.
void BM_InduceSharedCorpus(benchmark::State& state) {
  const std::string dir = PIPE_GRAMMAR_DATA_DIR;
  const pipeline::Corpus corpus = pg::read_jaog_corpus(dir + "/sentences.txt");
  pg::TuLearnerOptions options;
  options.beam_size = 8;
  options.restarts = static_cast<int>(state.range(0));
  options.seed = 1;
  size_t nodes = 0;
  for (auto _ : state) nodes += pg::learn_tu(corpus, options).grammar.nodes.size();
  benchmark::DoNotOptimize(nodes);
}

// Induction on the first `range(0)` shared sentences: range(1) = 0 the greedy port, 1 and 2 the
// discrepancy search (beam 8, 3 choices) with up to 1 (grammar.induce's default) or 2 departures
// (the compatibility pipelines). Score_A and Score_B of the result as counters.
void BM_InduceBySize(benchmark::State& state) {
  const std::string dir = PIPE_GRAMMAR_DATA_DIR;
  pipeline::Corpus corpus = pg::read_jaog_corpus(dir + "/sentences.txt");
  corpus.sentences.resize(std::min(corpus.sentences.size(), static_cast<size_t>(state.range(0))));
  pg::TuLearnerOptions options;
  if (state.range(1) > 0) {
    options.beam_size = 8;
    options.discrepancy_choices = 3;
    options.discrepancies = static_cast<int>(state.range(1));
  }
  pg::GrammarScores scores;
  for (auto _ : state) scores = pg::score_grammar(pg::learn_tu(corpus, options).grammar, corpus);
  state.counters["score_a"] = scores.score_a;
  state.counters["score_b"] = scores.score_b;
  state.counters["sentences"] = static_cast<double>(corpus.sentences.size());
}

}  // namespace

BENCHMARK(BM_InduceSharedCorpus)->Arg(0)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InduceBySize)->ArgsProduct({{10, 20, 40, 65}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_NextActionAllPrefixes_EarleyInputGrammar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NextActionAllPrefixes_JaogGrammar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ViterbiParse_EarleyInputGrammar)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
