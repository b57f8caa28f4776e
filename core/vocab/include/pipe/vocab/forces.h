// Hand forces projected onto an object's surface (mirroring paper, eq. 1): for each
// demonstration, the force magnitude at every surface vertex in every frame.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct VertexForceSeries {
  std::string demo_id;
  Eigen::VectorXd time;       // seconds, one per frame
  Eigen::MatrixXd magnitude;  // frames x vertices, newtons
};

struct PIPE_VOCAB_API VertexForces : Value {
  PIPE_VALUE_TYPE("VertexForces");
  ~VertexForces() override;
  std::string mesh_name;      // the vertex set the magnitudes live on
  Eigen::MatrixX3d vertices;  // that mesh's vertices, object frame, metres
  std::vector<VertexForceSeries> demos;
};

}  // namespace v0
}  // namespace pipeline
