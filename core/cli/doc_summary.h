// The one-line summary of a stage's documentation that `pipe plugins` prints.
#pragma once

#include <string>

namespace pipeline {
inline namespace v0 {

// The doc's first sentence, shortened at a word to at most `width` characters (with "...").
// A sentence ends at a full stop followed by a space and a capital, unless the word before it is
// an abbreviation the stage docs use ("eq.", "e.g.", "Fig.", "et al.", ...): the papers' citation
// style puts them mid-sentence.
std::string doc_summary(const std::string& doc, size_t width = 120);

}  // namespace v0
}  // namespace pipeline
