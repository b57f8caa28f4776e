// Tetrahedral volume meshes of deformable objects (the FEM plugin's TetGen output, or a mesh a
// user brings as TetGen .node/.ele/.face files).
#pragma once

#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>

namespace pipeline {
inline namespace v0 {

struct PIPE_VOCAB_API TetMesh : Value {
  PIPE_VALUE_TYPE("TetMesh");
  ~TetMesh() override;
  std::string name;
  Eigen::MatrixX3d vertices;       // metres, object frame
  Eigen::MatrixX4i tets;           // positively oriented: (v1-v0).((v2-v0)x(v3-v0)) > 0
  Eigen::MatrixX3i boundary_faces; // counter-clockwise seen from outside
  Eigen::VectorXi face_markers;    // one per boundary face (the input facet's marker), 0 if none
  // Per boundary face, the input surface triangle it lies on (-1 if unknown): TetGen may split
  // surface triangles, and this maps results on the added vertices back to the input surface.
  Eigen::VectorXi face_triangles;
  // The first `surface_vertex_count` vertices are the input surface's vertices, in its order,
  // so per-vertex results map back to that surface; 0 when the mesh came without a surface.
  int surface_vertex_count = 0;
};

}  // namespace v0
}  // namespace pipeline
