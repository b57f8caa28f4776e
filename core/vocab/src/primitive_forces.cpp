#include <pipe/vocab/primitive_forces.h>

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/json_integers.h>

#include <fmt/format.h>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

PrimitiveForces::~PrimitiveForces() = default;

namespace {

// A directory: vertices.npy, one force_<i>.npy (vertices x 3) per primitive, and
// primitives.json with the names, totals and solver statistics. Magnitudes are recomputed from
// the force vectors on reading.
nlohmann::json vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Vector3d read_vector3(const nlohmann::json& j, const std::string& what, const std::filesystem::path& file) {
  if (!j.is_array() || j.size() != 3) throw Error(fmt::format("{}: '{}' must be a list of 3 numbers", file.string(), what));
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

void write_primitive_forces(const Value& value, const std::filesystem::path& dir) {
  const auto& forces = dynamic_cast<const PrimitiveForces&>(value);
  std::filesystem::create_directories(dir);
  io::write_npy(dir / "vertices.npy", forces.vertices);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < forces.primitives.size(); ++i) {
    const PrimitiveForce& p = forces.primitives[i];
    const std::string file = fmt::format("force_{}.npy", i);
    io::write_npy(dir / file, p.force);
    list.push_back({{"primitive", p.primitive},
                    {"description", p.description},
                    {"force_file", file},
                    {"total_force", vector3(p.total_force)},
                    {"total_torque", vector3(p.total_torque)},
                    {"iterations", p.iterations},
                    {"relative_residual", p.relative_residual}});
  }
  io::write_json(dir / "primitives.json", {{"mesh_name", forces.mesh_name}, {"primitives", list}});
}

ValuePtr read_primitive_forces(const std::filesystem::path& dir, int /*version*/) {
  auto forces = std::make_shared<PrimitiveForces>();
  const auto index_file = dir / "primitives.json";
  const nlohmann::json index = io::read_json(index_file);
  const Eigen::MatrixXd vertices = io::read_npy(dir / "vertices.npy");
  if (vertices.rows() > 0 && vertices.cols() != 3)
    throw Error(fmt::format("{}: expected 3 columns, found {}", (dir / "vertices.npy").string(), vertices.cols()));
  forces->vertices = vertices;
  try {
    forces->mesh_name = index.at("mesh_name").get<std::string>();
    for (const auto& entry : index.at("primitives")) {
      PrimitiveForce p;
      p.primitive = entry.at("primitive").get<std::string>();
      p.description = entry.value("description", "");
      const auto force_file = dir / entry.at("force_file").get<std::string>();
      const Eigen::MatrixXd f = io::read_npy(force_file);
      if (f.rows() != vertices.rows() || f.cols() != 3)
        throw Error(fmt::format("{}: expected {} x 3 forces, found {} x {}", force_file.string(), vertices.rows(),
                                f.rows(), f.cols()));
      p.force = f;
      p.magnitude = p.force.rowwise().norm();
      p.total_force = read_vector3(entry.at("total_force"), "total_force", index_file);
      p.total_torque = read_vector3(entry.at("total_torque"), "total_torque", index_file);
      p.iterations = io::json_integer<int>(entry.at("iterations"));
      p.relative_residual = entry.value("relative_residual", 0.0);
      forces->primitives.push_back(std::move(p));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", index_file.string(), e.what()));
  }
  return forces;
}

void register_primitive_forces_types(Registry& r) {
  r.value_type<PrimitiveForces>(
      "Per-vertex forces the robot's primitives exert on an object (N), with totals and solver statistics.",
      Codec{1, 1, "", write_primitive_forces, read_primitive_forces});
}

}  // namespace

PIPE_VOCAB_TYPES(register_primitive_forces_types)

}  // namespace v0
}  // namespace pipeline
