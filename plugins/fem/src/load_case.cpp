#include "load_case.h"

#include "boundary.h"

#include <pipe/error.h>

#include <fmt/format.h>

namespace pipeline::fem {

namespace {

Eigen::Vector3d vector3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw Error(fmt::format("{} must be a list of 3 numbers", where));
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

std::vector<BoundaryRegion> parse_boundary(const nlohmann::json& spec, const TetMesh& mesh) {
  if (!spec.is_object()) throw Error("parameter 'boundary' must map region names to conditions");
  std::vector<BoundaryRegion> regions;
  for (const auto& [name, entry] : spec.items()) {
    const std::string where = fmt::format("boundary.{}", name);
    if (!entry.is_object()) throw Error(fmt::format("{} must be a map", where));
    for (const auto& [key, value] : entry.items())
      if (key != "plane" && key != "marker" && key != "tolerance" && key != "displacement" && key != "traction")
        throw Error(fmt::format("{}: unknown field '{}' (plane, marker, tolerance, displacement, traction)", where, key));
    BoundaryRegion r;
    r.name = name;
    if (entry.contains("plane") == entry.contains("marker"))
      throw Error(fmt::format("{}: give exactly one of 'plane' [nx, ny, nz, offset] or 'marker'", where));
    if (entry.contains("plane")) {
      const auto& p = entry["plane"];
      if (!p.is_array() || p.size() != 4) throw Error(fmt::format("{}.plane must be [nx, ny, nz, offset]", where));
      const double tolerance = entry.value("tolerance", 1e-9);
      r.faces = faces_on_plane(mesh, {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}, p[3].get<double>(),
                               tolerance);
    } else {
      if (!entry["marker"].is_number_integer()) throw Error(fmt::format("{}.marker must be an integer", where));
      r.faces = faces_with_marker(mesh, entry["marker"].get<int>());
    }
    if (r.faces.empty()) throw Error(fmt::format("{} selects no boundary face of mesh '{}'", where, mesh.name));
    r.vertices = face_vertices(mesh, r.faces);
    if (entry.contains("displacement") == entry.contains("traction"))
      throw Error(fmt::format("{}: give exactly one of 'displacement' or 'traction'", where));
    if (entry.contains("displacement")) {
      const auto& d = entry["displacement"];
      if (!d.is_array() || d.size() != 3)
        throw Error(fmt::format("{}.displacement must be a list of 3 numbers or nulls (null: free)", where));
      for (int a = 0; a < 3; ++a) {
        if (d[a].is_null()) continue;
        if (!d[a].is_number()) throw Error(fmt::format("{}.displacement[{}] must be a number or null", where, a));
        r.displacement[static_cast<size_t>(a)] = d[a].get<double>();
      }
    } else {
      r.traction = vector3(entry["traction"], where + ".traction");
    }
    regions.push_back(std::move(r));
  }
  return regions;
}

Eigen::VectorXd apply_boundary(const std::vector<BoundaryRegion>& regions, const TetMesh& mesh, StaticSolver& solver) {
  Eigen::VectorXd load = Eigen::VectorXd::Zero(3 * mesh.vertices.rows());
  for (const BoundaryRegion& r : regions) {
    if (r.traction) load += traction_load(mesh, r.faces, *r.traction);
    for (Eigen::Index v : r.vertices)
      for (int a = 0; a < 3; ++a)
        if (r.displacement[static_cast<size_t>(a)]) solver.prescribe(3 * v + a, mesh.vertices(v, a) + *r.displacement[static_cast<size_t>(a)]);
  }
  return load;
}

}  // namespace pipeline::fem
