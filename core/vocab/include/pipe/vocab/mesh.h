// Triangle surface meshes of manipulated objects (bottle, lid) and grippers.
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>

namespace pipeline {
inline namespace v0 {

struct PIPE_VOCAB_API TriangleMesh : Value {
  PIPE_VALUE_TYPE("TriangleMesh");
  ~TriangleMesh() override;
  std::string name;
  Eigen::MatrixX3d vertices;  // metres, in the object's own frame
  Eigen::MatrixX3i faces;     // counter-clockwise seen from outside
};

}  // namespace v0
}  // namespace pipeline
