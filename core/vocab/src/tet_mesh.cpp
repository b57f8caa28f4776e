#include <pipe/vocab/tet_mesh.h>

#include "integer_arrays.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

TetMesh::~TetMesh() = default;

namespace {

// A TetMesh is a directory: vertices.npy, tets.npy, boundary_faces.npy, face_markers.npy,
// face_triangles.npy and
// mesh.json (name, counts). Integer arrays are stored as float64 .npy, exact below 2^53.
template <class Int>
Eigen::MatrixXd as_double(const Int& m) {
  return m.template cast<double>();
}

Eigen::MatrixXi as_int(const Eigen::MatrixXd& m, const std::filesystem::path& file, Eigen::Index cols) {
  if (m.rows() > 0 && m.cols() != cols)
    throw Error(fmt::format("{}: expected {} columns, found {}", file.string(), cols, m.cols()));
  if (m.rows() == 0) return Eigen::MatrixXi(0, cols);
  return vocab::integer_array(m, file.string());
}

void write_tet_mesh(const Value& value, const std::filesystem::path& dir) {
  const auto& mesh = dynamic_cast<const TetMesh&>(value);
  std::filesystem::create_directories(dir);
  io::write_npy(dir / "vertices.npy", mesh.vertices);
  io::write_npy(dir / "tets.npy", as_double(mesh.tets));
  io::write_npy(dir / "boundary_faces.npy", as_double(mesh.boundary_faces));
  io::write_npy_vector(dir / "face_markers.npy", mesh.face_markers.cast<double>());
  io::write_npy_vector(dir / "face_triangles.npy", mesh.face_triangles.cast<double>());
  io::write_json(dir / "mesh.json", {{"name", mesh.name},
                                     {"vertices", mesh.vertices.rows()},
                                     {"tets", mesh.tets.rows()},
                                     {"boundary_faces", mesh.boundary_faces.rows()},
                                     {"surface_vertex_count", mesh.surface_vertex_count}});
}

ValuePtr read_tet_mesh(const std::filesystem::path& dir, int /*version*/) {
  auto mesh = std::make_shared<TetMesh>();
  nlohmann::json index = io::read_json(dir / "mesh.json");
  try {
    mesh->name = index.at("name").get<std::string>();
    mesh->surface_vertex_count = io::json_integer<int>(index.at("surface_vertex_count"));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", (dir / "mesh.json").string(), e.what()));
  }
  Eigen::MatrixXd v = io::read_npy(dir / "vertices.npy");
  if (v.rows() > 0 && v.cols() != 3)
    throw Error(fmt::format("{}: expected 3 columns, found {}", (dir / "vertices.npy").string(), v.cols()));
  mesh->vertices = v;
  mesh->tets = as_int(io::read_npy(dir / "tets.npy"), dir / "tets.npy", 4);
  mesh->boundary_faces = as_int(io::read_npy(dir / "boundary_faces.npy"), dir / "boundary_faces.npy", 3);
  Eigen::MatrixXi markers = as_int(io::read_npy(dir / "face_markers.npy"), dir / "face_markers.npy", 1);
  mesh->face_markers = markers.col(0);
  Eigen::MatrixXi triangles = as_int(io::read_npy(dir / "face_triangles.npy"), dir / "face_triangles.npy", 1);
  mesh->face_triangles = triangles.col(0);
  if (mesh->face_markers.size() != mesh->boundary_faces.rows() ||
      mesh->face_triangles.size() != mesh->boundary_faces.rows())
    throw Error(fmt::format("{}: {} face markers and {} face triangles for {} boundary faces", dir.string(),
                            mesh->face_markers.size(), mesh->face_triangles.size(), mesh->boundary_faces.rows()));
  const auto n = static_cast<int>(mesh->vertices.rows());
  if ((mesh->tets.size() > 0 && (mesh->tets.minCoeff() < 0 || mesh->tets.maxCoeff() >= n)) ||
      (mesh->boundary_faces.size() > 0 &&
       (mesh->boundary_faces.minCoeff() < 0 || mesh->boundary_faces.maxCoeff() >= n)))
    throw Error(fmt::format("{}: a vertex index is outside 0..{}", dir.string(), n - 1));
  return mesh;
}

void register_tet_mesh_types(Registry& r) {
  r.value_type<TetMesh>("Tetrahedral volume mesh: vertices (m), tets, boundary faces with markers.",
                        Codec{1, 1, "", write_tet_mesh, read_tet_mesh});
}

}  // namespace

PIPE_VOCAB_TYPES(register_tet_mesh_types)

}  // namespace v0
}  // namespace pipeline
