#include "tetgen_files.h"

#include <pipe/error.h>
#include <pipe/io.h>

#include <fmt/format.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace pipeline::fem {

namespace {

// The non-empty, comment-stripped lines of a TetGen file with their line numbers.
class TetgenReader {
 public:
  explicit TetgenReader(const std::filesystem::path& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw Error(fmt::format("{}: cannot open", path.string()));
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      lines_.push_back({number, line});
    }
  }

  // The next line's numbers; `at_least` of them are required.
  std::vector<double> numbers(size_t at_least, const char* what) {
    if (next_ >= lines_.size())
      throw Error(fmt::format("{}: ends before {} (after line {})", path_.string(), what,
                              lines_.empty() ? 0 : lines_.back().first));
    const auto& [number, text] = lines_[next_++];
    std::istringstream s(text);
    std::vector<double> values;
    std::string token;
    while (s >> token) {
      try {
        size_t used = 0;
        values.push_back(std::stod(token, &used));
        if (used != token.size()) throw std::invalid_argument(token);
      } catch (const std::exception&) {
        throw Error(fmt::format("{}:{}: '{}' is not a number ({})", path_.string(), number, token, what));
      }
    }
    if (values.size() < at_least)
      throw Error(fmt::format("{}:{}: expected at least {} numbers for {}, found {}", path_.string(), number,
                              at_least, what, values.size()));
    last_line_ = number;
    return values;
  }

  // A count the header announces, checked against the lines the file has left before anything
  // is allocated for it (a 10-byte file announcing 777555555 points took gigabytes).
  int count(double v, const char* what) const {
    const int n = integer(v, what);
    if (n > 0 && static_cast<size_t>(n) > lines_.size() - next_)
      fail(fmt::format("{} is {}, but only {} lines follow", what, n, lines_.size() - next_));
    return n;
  }

  int integer(double v, const char* what) const {
    // The range test comes first (and is false for NaN): casting a double outside the target type's
    // range is undefined behaviour (fuzz_tetgen_files found 7.8e24).
    if (!(v >= -2147483647.0 && v <= 2147483647.0) || v != std::floor(v))
      throw Error(fmt::format("{}:{}: {} must be an integer, found {}", path_.string(), last_line_, what, v));
    return static_cast<int>(v);
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(fmt::format("{}:{}: {}", path_.string(), last_line_, why));
  }

 private:
  std::filesystem::path path_;
  std::vector<std::pair<int, std::string>> lines_;
  size_t next_ = 0;
  int last_line_ = 0;
};

using FaceKey = std::array<int, 3>;
FaceKey sorted_key(int a, int b, int c) {
  FaceKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    return (static_cast<size_t>(k[0]) * 73856093u) ^ (static_cast<size_t>(k[1]) * 19349663u) ^
           (static_cast<size_t>(k[2]) * 83492791u);
  }
};

}  // namespace

void write_smesh(const std::filesystem::path& path, const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces,
                 const Eigen::VectorXi& markers) {
  std::string out;
  out += fmt::format("# surface for tetrahedralization\n{} 3 0 0\n", vertices.rows());
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
    out += fmt::format("{} {:.17g} {:.17g} {:.17g}\n", i, vertices(i, 0), vertices(i, 1), vertices(i, 2));
  out += fmt::format("{} 1\n", faces.rows());
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    out += fmt::format("3 {} {} {} {}\n", faces(f, 0), faces(f, 1), faces(f, 2), markers(f));
  out += "0\n0\n";  // no holes, no regions
  io::write_file_atomic(path, out);
}

TetMesh read_tetgen(const std::filesystem::path& base) {
  TetMesh mesh;
  mesh.name = base.filename().string();
  auto node_path = base;
  node_path += ".node";
  TetgenReader nodes(node_path);
  auto header = nodes.numbers(1, "the header (points, dimension, attributes, markers)");
  const int n = nodes.count(header[0], "the number of points");
  if (n <= 0) nodes.fail("the mesh has no points");
  if (header.size() > 1 && header[1] != 3) nodes.fail(fmt::format("dimension must be 3, found {}", header[1]));
  const int attributes = header.size() > 2 ? nodes.integer(header[2], "the number of attributes") : 0;
  const int has_marker = header.size() > 3 ? nodes.integer(header[3], "the boundary marker flag") : 0;
  mesh.vertices.resize(n, 3);
  int first_index = 0;
  for (int i = 0; i < n; ++i) {
    auto row = nodes.numbers(4, "a point (index x y z)");
    const int index = nodes.integer(row[0], "a point index");
    if (i == 0) {
      if (index != 0 && index != 1) nodes.fail(fmt::format("the first point index must be 0 or 1, found {}", index));
      first_index = index;
    }
    if (index != i + first_index)
      nodes.fail(fmt::format("point index {} out of sequence (expected {})", index, i + first_index));
    if (row.size() < static_cast<size_t>(4 + attributes + has_marker))
      nodes.fail("fewer values than the header's attributes and marker announce");
    mesh.vertices.row(i) << row[1], row[2], row[3];
  }

  auto ele_path = base;
  ele_path += ".ele";
  TetgenReader eles(ele_path);
  auto ele_header = eles.numbers(2, "the header (tetrahedra, nodes per tetrahedron, attributes)");
  const int m = eles.count(ele_header[0], "the number of tetrahedra");
  const int per = eles.integer(ele_header[1], "the number of nodes per tetrahedron");
  if (m <= 0) eles.fail("the mesh has no tetrahedra");
  if (per != 4)
    eles.fail(fmt::format("only linear tetrahedra (4 nodes) are supported, found {} nodes per tetrahedron", per));
  mesh.tets.resize(m, 4);
  for (int t = 0; t < m; ++t) {
    auto row = eles.numbers(5, "a tetrahedron (index n0 n1 n2 n3)");
    const int index = eles.integer(row[0], "a tetrahedron index");
    if (index != t + first_index)
      eles.fail(fmt::format("tetrahedron index {} out of sequence (expected {})", index, t + first_index));
    for (int k = 0; k < 4; ++k) {
      const int v = eles.integer(row[1 + k], "a node index") - first_index;
      if (v < 0 || v >= n)
        eles.fail(fmt::format("node {} is not a point of {}", v + first_index, node_path.filename().string()));
      mesh.tets(t, k) = v;
    }
  }

  Eigen::MatrixX3i marked;
  Eigen::VectorXi markers;
  auto face_path = base;
  face_path += ".face";
  if (std::filesystem::exists(face_path)) {
    TetgenReader faces(face_path);
    auto face_header = faces.numbers(1, "the header (faces, marker flag)");
    const int k = faces.count(face_header[0], "the number of faces");
    const int face_markers = face_header.size() > 1 ? faces.integer(face_header[1], "the marker flag") : 0;
    if (k < 0) faces.fail("negative number of faces");
    marked.resize(k, 3);
    markers = Eigen::VectorXi::Zero(k);
    for (int f = 0; f < k; ++f) {
      auto row = faces.numbers(4, "a face (index n0 n1 n2)");
      for (int c = 0; c < 3; ++c) {
        const int v = faces.integer(row[1 + c], "a node index") - first_index;
        if (v < 0 || v >= n)
          faces.fail(fmt::format("node {} is not a point of {}", v + first_index, node_path.filename().string()));
        marked(f, c) = v;
      }
      if (face_markers && row.size() > 4) markers(f) = faces.integer(row[4], "a face marker");
    }
  }
  complete_tet_mesh(mesh, marked, markers, base.string());
  return mesh;
}

void write_tetgen(const std::filesystem::path& base, const TetMesh& mesh) {
  auto with = [&](const char* ext) {
    auto p = base;
    p += ext;
    return p;
  };
  std::string node = fmt::format("{} 3 0 0\n", mesh.vertices.rows());
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    node += fmt::format("{} {:.17g} {:.17g} {:.17g}\n", i, mesh.vertices(i, 0), mesh.vertices(i, 1),
                        mesh.vertices(i, 2));
  std::string ele = fmt::format("{} 4 0\n", mesh.tets.rows());
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t)
    ele += fmt::format("{} {} {} {} {}\n", t, mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3));
  std::string face = fmt::format("{} 1\n", mesh.boundary_faces.rows());
  for (Eigen::Index f = 0; f < mesh.boundary_faces.rows(); ++f)
    face += fmt::format("{} {} {} {} {}\n", f, mesh.boundary_faces(f, 0), mesh.boundary_faces(f, 1),
                        mesh.boundary_faces(f, 2), mesh.face_markers.size() > f ? mesh.face_markers(f) : 0);
  io::write_file_atomic(with(".node"), node);
  io::write_file_atomic(with(".ele"), ele);
  io::write_file_atomic(with(".face"), face);
}

void complete_tet_mesh(TetMesh& mesh, const Eigen::MatrixX3i& marked_faces, const Eigen::VectorXi& markers,
                       const std::string& source) {
  const auto n = static_cast<int>(mesh.vertices.rows());
  // Local face k of a tet is opposite vertex k, listed so that it is counter-clockwise seen from
  // outside for a positively oriented tet.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::unordered_map<FaceKey, std::pair<int, FaceKey>, FaceKeyHash> once;  // key -> (count, oriented)
  once.reserve(static_cast<size_t>(mesh.tets.rows()) * 2);
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    for (int k = 0; k < 4; ++k)
      if (mesh.tets(t, k) < 0 || mesh.tets(t, k) >= n)
        throw Error(fmt::format("{}: tetrahedron {} uses vertex {} of {}", source, t, mesh.tets(t, k), n));
    Eigen::Vector3d a = mesh.vertices.row(mesh.tets(t, 0));
    Eigen::Matrix3d d;
    for (int k = 0; k < 3; ++k) d.col(k) = mesh.vertices.row(mesh.tets(t, k + 1)).transpose() - a;
    const double det = d.determinant();
    const double scale = std::pow(d.colwise().norm().maxCoeff(), 3);
    if (!(std::abs(det) > 1e-14 * scale))
      throw Error(fmt::format("{}: tetrahedron {} (vertices {} {} {} {}) is degenerate (zero volume)", source, t,
                              mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3)));
    if (det < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
    for (const auto& f : kFace) {
      FaceKey oriented{mesh.tets(t, f[0]), mesh.tets(t, f[1]), mesh.tets(t, f[2])};
      auto [it, inserted] = once.try_emplace(sorted_key(oriented[0], oriented[1], oriented[2]), 0, oriented);
      ++it->second.first;
      if (it->second.first > 2)
        throw Error(fmt::format("{}: face ({} {} {}) is shared by more than two tetrahedra", source, oriented[0],
                                oriented[1], oriented[2]));
    }
  }
  std::unordered_map<FaceKey, int, FaceKeyHash> marker_of;
  for (Eigen::Index f = 0; f < marked_faces.rows(); ++f)
    marker_of[sorted_key(marked_faces(f, 0), marked_faces(f, 1), marked_faces(f, 2))] = markers(f);
  // Sorted, so the boundary order does not depend on hash-table iteration.
  std::map<FaceKey, FaceKey> boundary;
  for (const auto& [key, value] : once)
    if (value.first == 1) boundary.emplace(key, value.second);
  mesh.boundary_faces.resize(static_cast<Eigen::Index>(boundary.size()), 3);
  mesh.face_markers.resize(static_cast<Eigen::Index>(boundary.size()));
  mesh.face_triangles = Eigen::VectorXi::Constant(static_cast<Eigen::Index>(boundary.size()), -1);
  Eigen::Index row = 0;
  for (const auto& [key, oriented] : boundary) {
    mesh.boundary_faces.row(row) << oriented[0], oriented[1], oriented[2];
    auto it = marker_of.find(key);
    mesh.face_markers(row) = it == marker_of.end() ? 0 : it->second;
    ++row;
  }
}

}  // namespace pipeline::fem
