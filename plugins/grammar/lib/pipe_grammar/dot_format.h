// Graphviz DOT export of an And-Or grammar. And nodes draw their children left to right in
// temporal order (ordering=out plus numbered edges, so the order stays readable where a shared
// child forces another layout); Or edges carry their branch probabilities.
#pragma once

#include <pipe/vocab/grammar.h>

#include <string>

namespace pipeline::grammar {

std::string format_dot(const AndOrGrammar& grammar, const std::string& title = "T-AOG");

}  // namespace pipeline::grammar
