// The And-Or grammar learner of Tu, Pavlovskaia and Zhu (NIPS 2013), as jAOG runs it and as the
// project's learning notes specify it (shared/notes/aog-learning.md, sections 2-6 and 10-11):
// start from the corpus, repeatedly add the And-Or fragment (a bicluster of the bigram matrix)
// with the largest gain in log posterior, rewrite the corpus, attach the new And node to earlier
// Or nodes where that gains, re-reduce upward, and stop when no fragment gains.
//
// Beyond the notes: a deterministic search over the fragment choices (and optional seeded random
// restarts) that returns, of every grammar it visits, the one of highest posterior as the papers
// state it (feeling-the-force and mirroring eq. 6, thesis eq. 5.1: ||G|| the size of the grammar,
// so identical sentences share one sentence node). jAOG's gains estimate Score_B instead, whose
// size counts the reduced corpus per sentence token; jAOG's search alone (beam 1, no search)
// returns where those gains stop.
//
// Unlike jAOG it is deterministic (no random seed order, no hash order), breaks every tie by
// the rules of notes section 10, and scores "x then y" and "y then x" as different fragments.
#pragma once

#include <pipe/vocab/grammar.h>

#include <string>
#include <vector>

namespace pipeline::grammar {

struct TuLearnerOptions {
  double alpha = 0.5;          // prior weight
  double dl1 = 2;              // description length of one Or-node child
  double dl2 = 3;              // description length of one And-node child (saved per reduction)
  double dl3 = 0;              // weight of the bicluster area |R||C| (off in jAOG)
  int context_range = 5;       // K: symbols on each side that make a context
  double min_gain = 0;         // fragments and attachments are accepted at gain >= min_gain
  // jAOG leaves the new And node's own two child slots out of the prior gain; true charges them.
  bool charge_and_node = false;
  // Hill-climb from every cell, not only from cells no earlier bicluster of the round covers.
  bool climb_from_every_cell = false;
  // Learners kept in jAOG's learner beam (notes, section 7); 1 is plain greedy search.
  int beam_size = 1;
  // Seeded random restarts after the search above: greedy runs that in each round learn one of
  // the `restart_choices` best fragments (uniformly, from `seed`) instead of the best. Every state
  // they pass competes by the posterior. 0 keeps jAOG's search.
  int restarts = 0;
  int restart_choices = 3;
  // Deterministic path search after the search above (0: off): starting from the greedy path of
  // fragment choices, try every path that departs from it in up to `discrepancies` rounds,
  // learning there one of the `discrepancy_choices` best fragments instead of the chosen one, and
  // the best fragment elsewhere (limited discrepancy search, Harvey and Ginsberg 1995). Every state
  // on every path competes by the posterior; when one beats every grammar so far, repeat from the
  // path to it, at most `discrepancy_passes` times. It draws no random numbers.
  int discrepancy_choices = 0;
  int discrepancies = 1;
  int discrepancy_passes = 8;
  unsigned long long seed = 0;
  int max_rounds = 10000;
  int max_climb_steps = 10000;
};

struct TuLearnerResult {
  AndOrGrammar grammar;
  double total_gain = 0;                 // jAOG's "total posterior gain"
  int fragments = 0, attachments = 0;
  int restart = -1;                      // the restart that produced the grammar; -1: the beam or discrepancy search
  std::vector<int> path;                 // search: the fragment rank learned in each round, up to the grammar returned
  int passes = 0;                        // discrepancy search: passes that found a better path
  std::vector<std::string> trace;        // one line per accepted step
};

TuLearnerResult learn_tu(const Corpus& corpus, const TuLearnerOptions& options = {});

// The grammar that memorises the corpus: the start Or over one And node per distinct sentence
// (a terminal for one-word sentences), weighted by sentence counts. The learner's starting point.
AndOrGrammar memorising_grammar(const Corpus& corpus);

}  // namespace pipeline::grammar
