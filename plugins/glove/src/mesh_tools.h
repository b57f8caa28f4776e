// Triangle meshes of the manipulated objects: loading (OBJ, STL, PLY and the other formats
// assimp reads), checks that a mesh is a closed, consistently oriented surface, and the
// parametric bottle and lid meshes of the papers' five bottles.
#pragma once

#include <pipe/vocab/mesh.h>

#include <filesystem>
#include <string>

namespace pipeline::glove {

// Throws pipeline::Error naming `source` and the face, vertex or edge at fault unless the mesh has
// finite vertices, valid non-degenerate faces, every edge shared by exactly two faces in
// opposite directions (closed and consistently oriented) and a positive enclosed volume (faces
// counter-clockwise seen from outside).
void check_closed_mesh(const TriangleMesh& mesh, const std::string& source);

// Enclosed volume by the divergence theorem (positive for outward-facing faces).
double signed_volume(const TriangleMesh& mesh);
double surface_area(const TriangleMesh& mesh);

// Reads a mesh file with assimp, merging all meshes of the scene in their node transforms,
// joining identical vertices (STL stores none shared) and scaling by `scale` (0.001 for
// millimetre files). The result must pass check_closed_mesh.
TriangleMesh load_mesh(const std::filesystem::path& file, double scale = 1.0);

// Geometry of one bottle, metres. The bottle's frame sits at the centre of its base, z up the
// axis; the lid's frame at the centre of the lid's underside, so a closed lid is at
// z = body_height in the bottle frame.
struct BottleGeometry {
  std::string name;
  double body_radius = 0.028, body_height = 0.1;
  double cap_radius = 0.03, cap_height = 0.06;
};

// The five bottles of the papers (bottle1 .. bottle5) and the robot bottles of bottles.yaml
// (bottle64 ...), whose cap height and grasp height come from that file.
BottleGeometry bottle_geometry(const std::string& bottle, const std::filesystem::path& bottles_yaml);

// A closed cylinder around the z axis from z0 to z0 + height with `segments` vertices around,
// `rings` rows of side faces and `cap_rings` concentric rings on each end disc, so that forces
// landing anywhere on it find vertices nearby.
TriangleMesh closed_cylinder(const std::string& name, double radius, double z0, double height, int segments, int rings,
                             int cap_rings);

TriangleMesh lid_mesh(const BottleGeometry& bottle, int segments = 32);
TriangleMesh bottle_body_mesh(const BottleGeometry& bottle, int segments = 32);

}  // namespace pipeline::glove
