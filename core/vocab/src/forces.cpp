#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/forces.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

VertexForces::~VertexForces() = default;

Eigen::MatrixXd VertexForces::points(size_t demo, Eigen::Index frame) const {
  if (demo >= demos.size()) throw Error(fmt::format("VertexForces: no demonstration {}", demo));
  const Eigen::MatrixXd& m = demos[demo].magnitude;
  if (frame < 0 || frame >= m.rows())
    throw Error(fmt::format("VertexForces: demonstration '{}' has no frame {}", demos[demo].demo_id, frame));
  Eigen::MatrixXd p(vertices.rows(), 4);
  p.leftCols<3>() = vertices;
  p.col(3) = m.row(frame).transpose();
  return p;
}

namespace {

// vertices.npy, then per demonstration <i>_time.npy, <i>_magnitude.npy, <i>_contact_total.npy.
void write_forces(const Value& v, const std::filesystem::path& dir) {
  const auto& f = dynamic_cast<const VertexForces&>(v);
  std::filesystem::create_directories(dir);
  io::write_npy(dir / "vertices.npy", f.vertices);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < f.demos.size(); ++i) {
    const std::string p = fmt::format("{:04d}", i);
    io::write_npy_vector(dir / (p + "_time.npy"), f.demos[i].time);
    io::write_npy(dir / (p + "_magnitude.npy"), f.demos[i].magnitude);
    io::write_npy_vector(dir / (p + "_contact_total.npy"), f.demos[i].contact_total);
    list.push_back({{"demo_id", f.demos[i].demo_id}, {"prefix", p}});
  }
  io::write_json(dir / "index.json", {{"type", "VertexForces"}, {"mesh_name", f.mesh_name}, {"demos", list}});
}

ValuePtr read_forces(const std::filesystem::path& dir, int) {
  const nlohmann::json j = io::read_json(dir / "index.json");
  if (j.value("type", "") != "VertexForces") throw Error(fmt::format("{}: not a VertexForces directory", dir.string()));
  auto out = std::make_shared<VertexForces>();
  out->mesh_name = j.value("mesh_name", "");
  out->vertices = io::read_npy(dir / "vertices.npy");
  for (const auto& e : j.at("demos")) {
    const std::string p = e.at("prefix").get<std::string>();
    VertexForceSeries s;
    s.demo_id = e.at("demo_id").get<std::string>();
    s.time = io::read_npy(dir / (p + "_time.npy")).col(0);
    s.magnitude = io::read_npy(dir / (p + "_magnitude.npy"));
    s.contact_total = io::read_npy(dir / (p + "_contact_total.npy")).col(0);
    if (s.magnitude.rows() != s.time.size() || s.magnitude.cols() != out->vertices.rows())
      throw Error(fmt::format("{}: demonstration '{}' is not frames x vertices", dir.string(), s.demo_id));
    out->demos.push_back(std::move(s));
  }
  return out;
}

void register_force_types(Registry& r) {
  r.value_type<VertexForces>("Hand forces projected onto a mesh: per demonstration, frames x vertices newtons.",
                             Codec{1, 1, "", write_forces, read_forces});
}

}  // namespace

PIPE_VOCAB_TYPES(register_force_types)

}  // namespace v0
}  // namespace pipeline
