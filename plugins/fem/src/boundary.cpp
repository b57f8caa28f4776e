#include "boundary.h"

#include <pipe/error.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pipeline::fem {

std::vector<Eigen::Index> faces_with_marker(const TetMesh& mesh, int marker) {
  std::vector<Eigen::Index> out;
  for (Eigen::Index f = 0; f < mesh.face_markers.size(); ++f)
    if (mesh.face_markers(f) == marker) out.push_back(f);
  return out;
}

std::vector<Eigen::Index> faces_on_plane(const TetMesh& mesh, const Eigen::Vector3d& normal, double offset,
                                         double tolerance) {
  const double length = normal.norm();
  if (!(length > 0)) throw Error("a boundary plane needs a non-zero normal");
  std::vector<Eigen::Index> out;
  for (Eigen::Index f = 0; f < mesh.boundary_faces.rows(); ++f) {
    bool on = true;
    for (int k = 0; k < 3; ++k)
      on = on && std::abs(mesh.vertices.row(mesh.boundary_faces(f, k)).dot(normal) / length - offset / length) <= tolerance;
    if (on) out.push_back(f);
  }
  return out;
}

std::vector<Eigen::Index> face_vertices(const TetMesh& mesh, const std::vector<Eigen::Index>& faces) {
  std::vector<Eigen::Index> v;
  for (Eigen::Index f : faces)
    for (int k = 0; k < 3; ++k) v.push_back(mesh.boundary_faces(f, k));
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

namespace {
Eigen::Vector3d area_vector(const TetMesh& mesh, Eigen::Index f) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.boundary_faces(f, 0)), b = mesh.vertices.row(mesh.boundary_faces(f, 1)),
                        c = mesh.vertices.row(mesh.boundary_faces(f, 2));
  return 0.5 * (b - a).cross(c - a);
}
}  // namespace

double faces_area(const TetMesh& mesh, const std::vector<Eigen::Index>& faces) {
  double area = 0;
  for (Eigen::Index f : faces) area += area_vector(mesh, f).norm();
  return area;
}

Eigen::VectorXd traction_load(const TetMesh& mesh, const std::vector<Eigen::Index>& faces,
                              const Eigen::Vector3d& traction) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * mesh.vertices.rows());
  for (Eigen::Index face : faces) {
    const double area = area_vector(mesh, face).norm();
    for (int k = 0; k < 3; ++k) f.segment<3>(3 * mesh.boundary_faces(face, k)) += area / 3 * traction;
  }
  return f;
}

Eigen::VectorXd gravity_load(const ElasticBody& body, double density, const Eigen::Vector3d& g) {
  const Eigen::VectorXd volumes = body.vertex_volumes();
  Eigen::VectorXd f(3 * body.vertex_count());
  for (Eigen::Index v = 0; v < body.vertex_count(); ++v) f.segment<3>(3 * v) = density * volumes(v) * g;
  return f;
}

}  // namespace pipeline::fem
