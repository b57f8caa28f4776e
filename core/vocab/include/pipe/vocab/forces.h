// Hand forces projected onto an object's surface (mirroring paper, eq. 1): for each
// demonstration, the force at every surface vertex in every frame: its magnitude and, where the
// projection knows the sensors' directions, the force vector.
#pragma once

#include <pipe/row_matrix.h>
#include <pipe/value.h>
#include <pipe/vocab/register.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pipeline {
inline namespace v0 {

struct VertexForceSeries {
  std::string demo_id;
  Eigen::VectorXd time;          // seconds, one per frame
  RowMatrix magnitude;           // frames x vertices, newtons
  Eigen::VectorXd contact_total; // per frame, newtons: the sensed force of the contacts that were
                                 // projected; each row of magnitude sums to it
  // frames x (3 * vertices), newtons, object frame: per vertex (x, y, z) the force on the object;
  // empty when only magnitudes are known (older caches, other producers).
  RowMatrix force;
};

struct PIPE_VOCAB_API VertexForces : Value {
  PIPE_VALUE_TYPE("VertexForces");
  ~VertexForces() override;
  std::string mesh_name;      // the vertex set the magnitudes live on
  Eigen::MatrixX3d vertices;  // that mesh's vertices, object frame, metres
  Eigen::MatrixX3d normals;   // their outward unit normals; empty when not known
  std::vector<VertexForceSeries> demos;

  // Frames x vertices, newtons, from the force vectors and the normals (pipeline::Error when
  // either is missing): the part pressing into the surface (along the inward normal; negative
  // pulls), and the magnitude of the part along the surface.
  Eigen::MatrixXd normal_part(size_t demo) const;
  Eigen::MatrixXd tangential_part(size_t demo) const;

  // The paper's 4-D view of one frame: per vertex (x, y, z, magnitude), vertices x 4.
  Eigen::MatrixXd points(size_t demo, Eigen::Index frame) const;
};

}  // namespace v0
}  // namespace pipeline
