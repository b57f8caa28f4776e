// Sampling parse trees from a T-AOG (mirroring paper, section 3.2: decompose every And node in
// order, pick one branch at every Or node) and the online update of the thesis, section 6.2
// (Viterbi-parse a successfully executed sequence and add its Or branches to the counts).
#pragma once

#include <pipe/vocab/grammar.h>

#include <optional>
#include <random>
#include <string>
#include <vector>

namespace pipeline::grammar {

// One derivation from the start symbol, Or branches drawn by their probabilities. A recursive
// grammar can derive very long sentences: a draw longer than max_length terminals is abandoned
// (nullopt) as soon as it exceeds it.
std::optional<ParseTree> sample_tree(const AndOrGrammar& grammar, std::mt19937_64& rng, size_t max_length);

// The terminal symbols at the leaves of a tree.
std::vector<std::string> tree_words(const AndOrGrammar& grammar, const ParseTree& tree);

struct UpdateResult {
  AndOrGrammar grammar;
  size_t branches_counted = 0;  // Or-branch uses added, over all sequences
};

// Adds `weight` to the count of every Or branch the Viterbi parse of each sequence uses.
// Throws pipeline::Error naming the first sequence the grammar cannot parse.
UpdateResult update_counts(const AndOrGrammar& grammar, const std::vector<std::vector<std::string>>& sequences,
                           double weight);

}  // namespace pipeline::grammar
