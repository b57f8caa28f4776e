// The text formats of jAOG (Tu et al.'s Java And-Or grammar learner): its grammar file
// (`grammar.txt`) and its corpus file (`sentences.txt`). Writing what was read reproduces the
// grammar file byte for byte.
#pragma once

#include <pipe/vocab/grammar.h>

#include <filesystem>
#include <map>
#include <string>

namespace pipeline::grammar {

// Grammar file: a header (Terminal#, AndNode#, OrNode#, StartSymbol, relation and combiner class),
// then sections Terminals, AndNodes, OrNodes with consecutive ids. And nodes whose children are
// not Or nodes (jAOG's sentence-level nodes) list their children sorted by id; their temporal
// order is the chain of `<i,j>` relations, which is how the model stores them.
AndOrGrammar parse_jaog_grammar(const std::string& text, const std::string& source);
AndOrGrammar read_jaog_grammar(const std::filesystem::path& path);
std::string format_jaog_grammar(const AndOrGrammar& grammar);

// Corpus file: terminal count, one terminal name a line, a blank line, sentence count, then one
// sentence a line as `index [start end]` tokens with consecutive positions.
Corpus parse_jaog_corpus(const std::string& text, const std::string& source);
Corpus read_jaog_corpus(const std::filesystem::path& path);
std::string format_jaog_corpus(const Corpus& corpus);

// Java's Double.toString for the values jAOG writes (counts): "64.0", "0.5", "1.0E-4".
std::string java_double(double value);

// `name,id` lines (annotation_mapping.txt). Returns id -> name.
std::map<long, std::string> read_symbol_mapping(const std::filesystem::path& path);
// Renames every symbol s that is an integer with s + offset in the mapping; others are an error
// naming the symbol. Used to turn jAOG's numeric terminals into action names.
void rename_symbols(Corpus& corpus, const std::map<long, std::string>& mapping, long offset, const std::string& source);
void rename_symbols(AndOrGrammar& grammar, const std::map<long, std::string>& mapping, long offset,
                    const std::string& source);

}  // namespace pipeline::grammar
