#include <pipe/vocab/executor.h>

namespace pipeline {
inline namespace v0 {

Executor::~Executor() = default;
ExecutionBackend::~ExecutionBackend() = default;

// A backend holds connections and callbacks, not data: it is registered without a codec and its
// stage is rerun rather than cached (no plugin registers a saved implementation of it).
static void register_executor_types(Registry& r) {
  r.value_type<ExecutionBackend>("Execution backend: makes the executor (simulated world, real robot) of each trial.");
}
PIPE_VOCAB_TYPES(register_executor_types)

}  // namespace v0
}  // namespace pipeline
