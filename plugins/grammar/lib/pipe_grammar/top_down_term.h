// The compatibility planner's top-down term (feeling-the-force paper, eq. 4 and 7) over one
// grammar, and the online grammar update of the thesis (section 6.2) that re-derives it.
#pragma once

#include "tu_learner.h"

#include <pipe/vocab/grammar.h>
#include <pipe/vocab/grammar_update.h>
#include <pipe/vocab/planning.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pipeline::grammar {

// p(next | prefix) from an Earley parser's prefix probabilities, "end" included.
std::shared_ptr<const TopDownTerm> make_top_down_term(const AndOrGrammar& grammar);

// Appends sentences given as words; a new word becomes a new symbol, carrying its hoi unit from
// `hoi_source` when that corpus has one for it.
void append_sentences(Corpus& corpus, const std::vector<std::vector<std::string>>& sentences,
                      const Corpus* hoi_source = nullptr);

// After successful executions: add the Or-branch counts of each executed sequence's Viterbi
// parse to the grammar, or, for sequences the grammar cannot parse (or always, with `reinduce`),
// induce the grammar again from its training corpus plus every executed sequence.
struct OnlineUpdateOptions {
  double weight = 1;  // count added per Or branch used
  bool reinduce = false;
  TuLearnerOptions learner;
};
std::shared_ptr<const GrammarUpdate> make_grammar_update(AndOrGrammar grammar, std::optional<Corpus> training,
                                                         OnlineUpdateOptions options);

}  // namespace pipeline::grammar
