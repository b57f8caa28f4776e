// Exact parsing of a complete sentence over spans (the inside algorithm of the learning notes,
// section 9.3, generalised to any rule length and to unit chains through R_U): the marginal
// probability p(x | G), and the Viterbi parse tree. Children of an And node always cover
// strictly shorter spans than the node, so recursion through And nodes terminates; unit chains
// within one span are summed (R_U) or maximised (the best chain) in closed form.
#pragma once

#include "rules.h"

#include <optional>
#include <vector>

namespace pipeline::grammar {

// log p(words | G); -inf when the grammar cannot produce them.
double inside_log_probability(const GrammarRules& rules, const std::vector<int>& words);

// The most probable derivation of `words`, as a tree of grammar nodes (Or nodes record their
// branch), with its log probability; nullopt when the grammar cannot produce the words.
std::optional<ParseTree> viterbi_parse(const GrammarRules& rules, const std::vector<int>& words);

}  // namespace pipeline::grammar
