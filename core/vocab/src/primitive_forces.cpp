#include <pipe/vocab/primitive_forces.h>

namespace pipeline {
inline namespace v0 {

PrimitiveForces::~PrimitiveForces() = default;

}  // namespace v0
}  // namespace pipeline
