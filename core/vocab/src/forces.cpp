#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/forces.h>

#include <fmt/format.h>

namespace pipeline {
inline namespace v0 {

VertexForces::~VertexForces() = default;

Eigen::MatrixXd VertexForces::points(size_t demo, Eigen::Index frame) const {
  if (demo >= demos.size()) throw Error(fmt::format("VertexForces: no demonstration {}", demo));
  const RowMatrix& m = demos[demo].magnitude;
  if (frame < 0 || frame >= m.rows())
    throw Error(fmt::format("VertexForces: demonstration '{}' has no frame {}", demos[demo].demo_id, frame));
  Eigen::MatrixXd p(vertices.rows(), 4);
  p.leftCols<3>() = vertices;
  p.col(3) = m.row(frame).transpose();
  return p;
}

namespace {

// Per frame and vertex, the force's component along the inward normal and the rest.
struct Split {
  Eigen::MatrixXd normal, tangential;
};

Split split_forces(const VertexForces& f, size_t demo) {
  if (demo >= f.demos.size()) throw Error(fmt::format("VertexForces: no demonstration {}", demo));
  const VertexForceSeries& s = f.demos[demo];
  const Eigen::Index nv = f.vertices.rows();
  if (s.force.size() == 0 || f.normals.rows() != nv)
    throw Error(fmt::format("VertexForces on mesh '{}': demonstration '{}' has no force vectors or the mesh no normals "
                            "(project with glove.project_forces)",
                            f.mesh_name, s.demo_id));
  Split out{Eigen::MatrixXd(s.force.rows(), nv), Eigen::MatrixXd(s.force.rows(), nv)};
  for (Eigen::Index t = 0; t < s.force.rows(); ++t)
    for (Eigen::Index v = 0; v < nv; ++v) {
      const Eigen::Vector3d force = s.force.row(t).segment<3>(3 * v).transpose();
      const double pressing = -force.dot(f.normals.row(v).transpose());
      out.normal(t, v) = pressing;
      out.tangential(t, v) = (force + pressing * f.normals.row(v).transpose()).norm();
    }
  return out;
}

}  // namespace

Eigen::MatrixXd VertexForces::normal_part(size_t demo) const { return split_forces(*this, demo).normal; }
Eigen::MatrixXd VertexForces::tangential_part(size_t demo) const { return split_forces(*this, demo).tangential; }

namespace {

// vertices.npy (and normals.npy when known), then per demonstration <i>_time.npy,
// <i>_magnitude.npy, <i>_contact_total.npy and, when known, <i>_force.npy.
void write_forces(const Value& v, const std::filesystem::path& dir) {
  const auto& f = dynamic_cast<const VertexForces&>(v);
  std::filesystem::create_directories(dir);
  io::write_npy(dir / "vertices.npy", f.vertices);
  if (f.normals.rows() > 0) io::write_npy(dir / "normals.npy", f.normals);
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < f.demos.size(); ++i) {
    const std::string p = fmt::format("{:04d}", i);
    io::write_npy_vector(dir / (p + "_time.npy"), f.demos[i].time);
    io::write_npy_rows(dir / (p + "_magnitude.npy"), f.demos[i].magnitude);
    io::write_npy_vector(dir / (p + "_contact_total.npy"), f.demos[i].contact_total);
    if (f.demos[i].force.size() > 0) io::write_npy_rows(dir / (p + "_force.npy"), f.demos[i].force);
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
  if (std::filesystem::exists(dir / "normals.npy")) {
    out->normals = io::read_npy(dir / "normals.npy");
    if (out->normals.rows() != out->vertices.rows())
      throw Error(fmt::format("{}: {} normals for {} vertices", (dir / "normals.npy").string(), out->normals.rows(),
                              out->vertices.rows()));
  }
  for (const auto& e : j.at("demos")) {
    const std::string p = e.at("prefix").get<std::string>();
    VertexForceSeries s;
    s.demo_id = e.at("demo_id").get<std::string>();
    s.time = io::read_npy(dir / (p + "_time.npy")).col(0);
    s.magnitude = io::read_npy_rows(dir / (p + "_magnitude.npy"));
    s.contact_total = io::read_npy(dir / (p + "_contact_total.npy")).col(0);
    if (s.magnitude.rows() != s.time.size() || s.magnitude.cols() != out->vertices.rows())
      throw Error(fmt::format("{}: demonstration '{}' is not frames x vertices", dir.string(), s.demo_id));
    if (std::filesystem::exists(dir / (p + "_force.npy"))) {
      s.force = io::read_npy_rows(dir / (p + "_force.npy"));
      if (s.force.rows() != s.time.size() || s.force.cols() != 3 * out->vertices.rows())
        throw Error(fmt::format("{}: demonstration '{}' is not frames x (3 x vertices)",
                                (dir / (p + "_force.npy")).string(), s.demo_id));
    }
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
