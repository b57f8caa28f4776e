#include <pipe/vocab/planning.h>

namespace pipeline {
inline namespace v0 {

TopDownTerm::~TopDownTerm() = default;
BottomUpTerm::~BottomUpTerm() = default;

// Planning terms are interfaces with behaviour, so the vocabulary gives them no codec: the plugin
// implementing one registers the codec of its class (Registry::implementation), and pipe writes
// a manifest naming it beside the implementation's files.
static void register_planning_types(Registry& r) {
  r.value_type<TopDownTerm>("Top-down planning term: p(next action | actions so far), from a grammar.");
  r.value_type<BottomUpTerm>("Bottom-up planning term: p(next action | robot observation, current action).");
}
PIPE_VOCAB_TYPES(register_planning_types)

}  // namespace v0
}  // namespace pipeline
