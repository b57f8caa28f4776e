#include <pipe/vocab/grammar_update.h>

namespace pipeline {
inline namespace v0 {

GrammarUpdate::~GrammarUpdate() = default;

namespace {
void register_grammar_update_types(Registry& r) {
  r.value_type<GrammarUpdate>("Re-derives a top-down term from the grammar's corpus plus executed sequences");
}
}  // namespace

PIPE_VOCAB_TYPES(register_grammar_update_types)

}  // namespace v0
}  // namespace pipeline
