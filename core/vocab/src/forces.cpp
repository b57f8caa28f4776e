#include <pipe/vocab/forces.h>

namespace pipeline {
inline namespace v0 {

VertexForces::~VertexForces() = default;

}  // namespace v0
}  // namespace pipeline
