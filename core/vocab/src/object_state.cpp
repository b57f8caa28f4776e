#include <pipe/vocab/object_state.h>

namespace pipeline {
inline namespace v0 {

ObjectStates::~ObjectStates() = default;

}  // namespace v0
}  // namespace pipeline
