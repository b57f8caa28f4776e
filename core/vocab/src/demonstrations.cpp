#include <pipe/vocab/demonstrations.h>

namespace pipe {
inline namespace v0 {

Demonstrations::~Demonstrations() = default;

}  // namespace v0
}  // namespace pipe
