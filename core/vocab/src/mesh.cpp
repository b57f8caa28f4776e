#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/vocab/mesh.h>

#include <fmt/format.h>

#include <sstream>
#include <vector>

namespace pipeline {
inline namespace v0 {

TriangleMesh::~TriangleMesh() = default;

namespace {

// Wavefront OBJ, so that any mesh viewer opens a cached mesh: `o name`, `v x y z` (shortest
// round-trip form), `f a b c` (1-based).
void write_obj(const Value& v, const std::filesystem::path& path) {
  const auto& m = dynamic_cast<const TriangleMesh&>(v);
  std::string out = "# pipe TriangleMesh 1 (metres, faces counter-clockwise seen from outside)\n";
  out += fmt::format("o {}\n", m.name.empty() ? "mesh" : m.name);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    out += fmt::format("v {} {} {}\n", m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    out += fmt::format("f {} {} {}\n", m.faces(f, 0) + 1, m.faces(f, 1) + 1, m.faces(f, 2) + 1);
  io::write_file_atomic(path, out);
}

// Reads back what write_obj writes (general OBJ files go through glove.load_mesh).
ValuePtr read_obj(const std::filesystem::path& path, int) {
  std::istringstream in(io::read_file(path));
  auto m = std::make_shared<TriangleMesh>();
  std::vector<double> v;
  std::vector<int> f;
  size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "o") {
      l >> m->name;
    } else if (tag == "v") {
      double x, y, z;
      if (!(l >> x >> y >> z)) throw Error(fmt::format("{}:{}: bad vertex", path.string(), line_no));
      v.insert(v.end(), {x, y, z});
    } else if (tag == "f") {
      int a, b, c;
      if (!(l >> a >> b >> c)) throw Error(fmt::format("{}:{}: bad face", path.string(), line_no));
      f.insert(f.end(), {a - 1, b - 1, c - 1});
    } else if (!tag.empty() && tag[0] != '#') {
      throw Error(fmt::format("{}:{}: unexpected '{}'", path.string(), line_no, tag));
    }
  }
  const auto nv = static_cast<Eigen::Index>(v.size() / 3), nf = static_cast<Eigen::Index>(f.size() / 3);
  m->vertices.resize(nv, 3);
  for (Eigen::Index i = 0; i < nv; ++i) m->vertices.row(i) << v[3 * i], v[3 * i + 1], v[3 * i + 2];
  m->faces.resize(nf, 3);
  for (Eigen::Index i = 0; i < nf; ++i) {
    m->faces.row(i) << f[3 * i], f[3 * i + 1], f[3 * i + 2];
    if ((m->faces.row(i).array() < 0).any() || (m->faces.row(i).array() >= nv).any())
      throw Error(fmt::format("{}: face {} refers to a missing vertex", path.string(), i));
  }
  return m;
}

void register_mesh_types(Registry& r) {
  r.value_type<TriangleMesh>("A triangle surface mesh in metres, faces counter-clockwise seen from outside.",
                             Codec{1, 1, "obj", write_obj, read_obj});
}

}  // namespace

PIPE_VOCAB_TYPES(register_mesh_types)

}  // namespace v0
}  // namespace pipeline
