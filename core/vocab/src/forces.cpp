#include <pipe/vocab/forces.h>

namespace pipe {
inline namespace v0 {

VertexForces::~VertexForces() = default;

}  // namespace v0
}  // namespace pipe
