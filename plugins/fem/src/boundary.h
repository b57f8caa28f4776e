// Selecting boundary regions of a tet mesh (by TetGen face marker or by a plane) and the dead
// loads applied on them or on the whole volume.
#pragma once

#include "elastic_body.h"

#include <pipe/vocab/tet_mesh.h>

#include <Eigen/Core>

#include <vector>

namespace pipeline::fem {

// Boundary faces whose marker is `marker`.
std::vector<Eigen::Index> faces_with_marker(const TetMesh& mesh, int marker);
// Boundary faces whose three vertices lie within `tolerance` (m) of the plane n.x = offset
// (n is normalised here).
std::vector<Eigen::Index> faces_on_plane(const TetMesh& mesh, const Eigen::Vector3d& normal, double offset,
                                         double tolerance);
// The distinct vertices of these faces, ascending.
std::vector<Eigen::Index> face_vertices(const TetMesh& mesh, const std::vector<Eigen::Index>& faces);
double faces_area(const TetMesh& mesh, const std::vector<Eigen::Index>& faces);

// A traction t (Pa, per reference area, fixed direction) on these faces, as consistent nodal
// forces of linear triangles (a third of each face's force to each of its vertices).
Eigen::VectorXd traction_load(const TetMesh& mesh, const std::vector<Eigen::Index>& faces,
                              const Eigen::Vector3d& traction);
// Gravity on the body's mass (density kg/m^3, g m/s^2), lumped to the vertices; exact for a
// uniform field on linear tetrahedra.
Eigen::VectorXd gravity_load(const ElasticBody& body, double density, const Eigen::Vector3d& g);

}  // namespace pipeline::fem
