// One static load case read from a stage's parameters: named boundary regions, selected by a
// TetGen face marker or by a plane, each with a prescribed displacement (any subset of x, y, z)
// or a dead traction. For example (YAML):
//   boundary:
//     base: {plane: [0, 0, 1, 0], displacement: [0, 0, 0]}          # n.x = offset, clamped
//     top:  {plane: [0, 0, 1, 0.06], displacement: [0, 0, -0.006]}  # moved 6 mm down
//     side: {marker: 3, displacement: [null, 0, null]}              # roller: only y held
//     load: {marker: 6, traction: [0, 0, -1000]}                    # Pa, per reference area
#pragma once

#include "static_solver.h"

#include <pipe/vocab/tet_mesh.h>

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pipeline::fem {

struct BoundaryRegion {
  std::string name;
  std::vector<Eigen::Index> faces;
  std::vector<Eigen::Index> vertices;
  std::array<std::optional<double>, 3> displacement;  // m, per axis; empty: free
  std::optional<Eigen::Vector3d> traction;             // Pa
};

// Throws pipeline::Error naming the region and field on a malformed entry or an empty selection.
std::vector<BoundaryRegion> parse_boundary(const nlohmann::json& spec, const TetMesh& mesh);

// Prescribes the displacements on `solver` and returns the traction loads.
Eigen::VectorXd apply_boundary(const std::vector<BoundaryRegion>& regions, const TetMesh& mesh, StaticSolver& solver);

}  // namespace pipeline::fem
