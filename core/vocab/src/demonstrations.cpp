#include <pipe/vocab/demonstrations.h>

namespace pipeline {
inline namespace v0 {

Demonstrations::~Demonstrations() = default;

}  // namespace v0
}  // namespace pipeline
