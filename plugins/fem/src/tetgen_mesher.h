// Tetrahedralization by the TetGen executable (Si 2015), run as a separate program: TetGen is
// AGPL-3, and calling its executable on files keeps it out of pipe's (MIT) binaries. Results are
// cached by a hash of the surface, the switches and the executable.
#pragma once

#include <pipe/vocab/tet_mesh.h>

#include <Eigen/Core>

#include <chrono>
#include <filesystem>
#include <string>

namespace pipeline::fem {

struct TetgenOptions {
  double max_radius_edge_ratio = 1.5;  // -q bound on circumradius / shortest edge; 0: no quality refinement
  double min_dihedral_deg = 0;         // -q.../angle, degrees; 0: TetGen's default
  double max_volume = 0;               // -a, m^3; 0: unbounded
  bool preserve_surface = true;        // -Y: no Steiner points on the surface
  std::string executable = "tetgen";
  std::filesystem::path cache_dir;     // empty: no cache
  std::chrono::seconds timeout{600};
};

// TetGen's command-line switches for these options (always -p: a piecewise linear complex, -z:
// zero-based indices).
std::string tetgen_switches(const TetgenOptions& options);

struct TetgenResult {
  TetMesh mesh;
  bool from_cache = false;
  std::string switches;
};

// Checks the surface (check_closed_surface), then meshes it. The mesh's first vertices are the
// surface's, in order (surface_vertex_count); every boundary face knows the surface triangle it
// lies on (face_triangles) and carries that triangle's marker. Throws pipeline::Error with TetGen's
// own diagnosis when it fails.
TetgenResult tetrahedralize(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces,
                            const Eigen::VectorXi& markers, const std::string& name, const TetgenOptions& options);

}  // namespace pipeline::fem
