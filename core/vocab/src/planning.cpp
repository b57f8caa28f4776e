#include <pipe/vocab/planning.h>

namespace pipeline {
inline namespace v0 {

TopDownTerm::~TopDownTerm() = default;
BottomUpTerm::~BottomUpTerm() = default;

// Planning terms are objects with behaviour that live in memory; the stages that make them are
// cheap (they wrap a grammar or trained networks), so they are rerun rather than cached.
static void register_planning_types(Registry& r) {
  r.value_type<TopDownTerm>("Top-down planning term: p(next action | actions so far), from a grammar.");
  r.value_type<BottomUpTerm>("Bottom-up planning term: p(next action | robot observation, current action).");
}
PIPE_VOCAB_TYPES(register_planning_types)

}  // namespace v0
}  // namespace pipeline
