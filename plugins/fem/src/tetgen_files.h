// TetGen's file formats (https://wias-berlin.de/software/tetgen/fformats.html): the .smesh
// surface we hand to the mesher, and the .node/.ele/.face volume mesh it writes, which users may
// also bring themselves. Indices may start at 0 or 1, as TetGen allows; errors name file and line.
#pragma once

#include <pipe/vocab/tet_mesh.h>

#include <Eigen/Core>

#include <filesystem>

namespace pipeline::fem {

// Writes a surface as a .smesh: one triangular facet per face, facet marker = markers(f).
void write_smesh(const std::filesystem::path& path, const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces,
                 const Eigen::VectorXi& markers);

// Reads base.node, base.ele and, when present, base.face (its markers become face_markers).
// Tets are re-oriented positively and the boundary is recomputed from the tets, so files from any
// source give a consistent mesh. face_triangles is -1 and surface_vertex_count 0.
TetMesh read_tetgen(const std::filesystem::path& base);

// Writes base.node, base.ele, base.face (0-based, boundary markers on faces).
void write_tetgen(const std::filesystem::path& base, const TetMesh& mesh);

// Orients every tet positively, and sets boundary_faces (outward) from the faces used by one tet
// only. Markers of the boundary faces are looked up in `marked_faces` (any orientation; -> 0 when
// absent). Throws pipeline::Error on a degenerate tet or an index out of range, naming `source`.
void complete_tet_mesh(TetMesh& mesh, const Eigen::MatrixX3i& marked_faces, const Eigen::VectorXi& markers,
                       const std::string& source);

}  // namespace pipeline::fem
