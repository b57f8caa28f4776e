#include <pipe/error.h>
#include <pipe/vocab/forces.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

VertexForces::~VertexForces() = default;

Eigen::MatrixXd VertexForces::points(size_t demo, Eigen::Index frame) const {
  if (demo >= demos.size()) throw Error(fmt::format("VertexForces: no demonstration {}", demo));
  const Eigen::MatrixXd& m = demos[demo].magnitude;
  if (frame < 0 || frame >= m.rows())
    throw Error(fmt::format("VertexForces: demonstration '{}' has no frame {}", demos[demo].demo_id, frame));
  Eigen::MatrixXd p(vertices.rows(), 4);
  p.leftCols<3>() = vertices;
  p.col(3) = m.row(frame).transpose();
  return p;
}

}  // namespace v0
}  // namespace pipeline
