#include <pipe/vocab/mesh.h>

namespace pipeline {
inline namespace v0 {

TriangleMesh::~TriangleMesh() = default;

}  // namespace v0
}  // namespace pipeline
