#include <pipe/vocab/object_state.h>

namespace pipe {
inline namespace v0 {

ObjectStates::~ObjectStates() = default;

}  // namespace v0
}  // namespace pipe
