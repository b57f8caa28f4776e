// Stolcke's (1995) probabilistic Earley parser, incremental: feed one terminal at a time and read,
// after every prefix, the distribution of the next terminal (including the end of the sentence)
// and the prefix probability p(prefix ...) of the feeling-the-force paper's eq. 7.
//
// States carry forward (alpha) and inner (gamma) probabilities. Prediction uses the left-corner
// closure R_L and completion the unit-production closure R_U (Stolcke, sections 4.5-4.6), so
// left recursion and unit cycles cost nothing extra. Against underflow, the values at position k
// are kept divided by the prefix probability p(x_1..x_k) (inner values of a span j..k by
// p(x_1..x_k) / p(x_1..x_j)); the scale factors are exactly the conditional probabilities of
// the words read, and their logs sum to the log prefix probability.
#pragma once

#include "rules.h"

#include <string>

#include <memory>
#include <vector>

namespace pipeline::grammar {

// The parser's tables for one grammar; immutable, shared by any number of charts.
class EarleyParser {
 public:
  explicit EarleyParser(std::shared_ptr<const GrammarRules> rules);
  const GrammarRules& rules() const { return *rules_; }

 private:
  friend class EarleyChart;
  static constexpr int kNone = 0x7fffffff;
  std::shared_ptr<const GrammarRules> rules_;
  // Dotted rules with the dot after 1..len symbols; id = base[rule] + dot - 1. The extra
  // rule "S' -> S" has ids start_open (dot 0) and start_done (dot 1).
  std::vector<int> base_;
  std::vector<int> dotted_rule_;
  std::vector<Symbol> dotted_next_;  // symbol after the dot, kNone when complete
  std::vector<char> dotted_completer_;  // complete and not a unit rule: completes others
  int start_open_ = 0, start_done_ = 0;
  std::vector<std::vector<int>> rules_first_terminal_;     // by terminal
  std::vector<std::vector<int>> rules_first_nonterminal_;  // by nonterminal
  std::vector<std::vector<std::pair<int, double>>> unit_into_;         // Y -> [(Z, R_U[Z][Y])]
  std::vector<std::vector<std::pair<int, double>>> left_corner_rows_;  // Z -> [(Y, R_L[Z][Y])]
};

class EarleyChart {
 public:
  explicit EarleyChart(std::shared_ptr<const EarleyParser> parser);

  // Back to the empty prefix.
  void reset();
  size_t length() const { return words_.size(); }
  const std::vector<int>& words() const { return words_; }

  // p(next = t | prefix) for every terminal t into `terminals` (resized), and p(end | prefix).
  // For a consistent grammar they sum to 1 when the prefix is possible.
  void next(std::vector<double>& terminals, double& end) const;
  double end_probability() const { return positions_[used_ - 1].end; }
  // Reads terminal t. Returns p(t | prefix); when that is 0 the chart is left unchanged.
  double scan(int terminal);
  // log p(x_1..x_k ...) of the current prefix: the probability that a sentence starts with it.
  double log_prefix_probability() const { return log_prefix_; }
  // log p(sentence = prefix), -inf if the prefix is not a complete sentence.
  double log_sentence_probability() const;

 private:
  struct State {
    int dotted = 0;
    int origin = 0;
    double alpha = 0, gamma = 0;
    int next_waiting = -1;  // next state at this position waiting on the same symbol
  };
  struct Position {
    std::vector<State> states;
    std::vector<int> waiting_nonterminal;  // head state index by nonterminal, -1 if none
    std::vector<int> waiting_terminal;     // head state index by terminal
    std::vector<double> prediction;        // e[Y] = sum_Z A_Z R_L[Z][Y]
    double end = 0;                        // alpha of S' -> S . (scaled): p(end | prefix)
  };

  void add(Position& at, int dotted, int origin, double alpha, double gamma);
  void complete(size_t k);
  void predict(size_t k);
  Position& new_position();

  std::shared_ptr<const EarleyParser> parser_;
  std::vector<Position> positions_;  // positions_[k] after k words; only [0, used_) are live
  size_t used_ = 0;
  std::vector<int> words_;
  double log_prefix_ = 0;
  // (dotted, origin) -> state index at the position being built.
  std::vector<int> slot_;
  std::vector<size_t> touched_;
  size_t stride_ = 0;
  std::vector<std::vector<int>> buckets_;  // completers by origin
};

}  // namespace pipeline::grammar

namespace pipeline::grammar {

// What may follow a prefix: p(t | prefix) per terminal (in the grammar's terminal order),
// p(end | prefix), and log p(prefix ...).
struct NextSymbols {
  std::vector<std::string> symbols;
  std::vector<double> probability;
  double end = 0;
  double log_prefix_probability = 0;
};

// Parses `prefix` once. Throws pipeline::Error listing the vocabulary for an unknown symbol, and
// naming the first word that cannot follow when the prefix has probability zero.
NextSymbols predict_next(const EarleyParser& parser, const std::vector<std::string>& prefix);

}  // namespace pipeline::grammar
