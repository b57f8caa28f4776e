// Grammar scores of the learning notes, section 9: Score_B, the objective jAOG's gains add up to
// (Viterbi-parse every sentence and recount the Or branches; size per sentence token), and
// Score_A, the implementation-independent posterior (inside probabilities; size counts every
// node's children once). Both use the same alpha, dl1 and dl2.
#pragma once

#include <pipe/vocab/grammar.h>

#include <cstddef>

namespace pipeline::grammar {

struct ScoreWeights {
  double alpha = 0.5, dl1 = 2, dl2 = 3;
};

struct GrammarScores {
  size_t sentences = 0;
  size_t unparsed = 0;                  // sentences of probability 0 (Score_A and Score_B are -inf)
  double log_likelihood = 0;            // sum of ln p(x|G), inside (marginal)
  double viterbi_log_likelihood = 0;    // sum of ln p(best parse of x)
  double size_a = 0;                    // ||G||_A
  double score_a = 0;                   // log_likelihood - alpha ||G||_A
  double recount_log_likelihood = 0;    // sum over Or nodes of sum_i w_i ln(w_i / W), Viterbi recounts
  double size_b = 0;                    // ||G||_B
  double score_b = 0;                   // recount_log_likelihood - alpha ||G||_B
};

GrammarScores score_grammar(const AndOrGrammar& grammar, const Corpus& corpus, const ScoreWeights& weights = {});

}  // namespace pipeline::grammar
