#include <pipe/vocab/mesh.h>

namespace pipe {
inline namespace v0 {

TriangleMesh::~TriangleMesh() = default;

}  // namespace v0
}  // namespace pipe
