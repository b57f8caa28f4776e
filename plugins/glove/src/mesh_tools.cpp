#include "mesh_tools.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/yaml.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <string_view>
#include <utility>
#include <vector>

namespace pipeline::glove {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d vertex(const TriangleMesh& m, int i) { return m.vertices.row(i).transpose(); }

}  // namespace

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    v += vertex(m, m.faces(f, 0)).dot(vertex(m, m.faces(f, 1)).cross(vertex(m, m.faces(f, 2))));
  return v / 6.0;
}

double surface_area(const TriangleMesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    const Eigen::Vector3d p = vertex(m, m.faces(f, 0));
    a += 0.5 * (vertex(m, m.faces(f, 1)) - p).cross(vertex(m, m.faces(f, 2)) - p).norm();
  }
  return a;
}

void check_closed_mesh(const TriangleMesh& m, const std::string& source) {
  const Eigen::Index nv = m.vertices.rows();
  if (nv < 4 || m.faces.rows() < 4)
    throw Error(fmt::format("{}: mesh '{}' has {} vertices and {} faces, too few for a closed surface", source, m.name,
                            nv, m.faces.rows()));
  for (Eigen::Index v = 0; v < nv; ++v)
    if (!m.vertices.row(v).allFinite()) throw Error(fmt::format("{}: vertex {} is not finite", source, v));
  // Each directed edge must occur once, and its reverse once: then every edge joins exactly two
  // faces that agree on orientation.
  std::map<std::pair<int, int>, Eigen::Index> directed;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces(f, k);
      if (a < 0 || a >= nv) throw Error(fmt::format("{}: face {} refers to vertex {}, the mesh has {}", source, f, a, nv));
    }
    const int a = m.faces(f, 0), b = m.faces(f, 1), c = m.faces(f, 2);
    if (a == b || b == c || a == c) throw Error(fmt::format("{}: face {} repeats a vertex ({} {} {})", source, f, a, b, c));
    for (auto [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      auto [it, inserted] = directed.emplace(std::pair{p, q}, f);
      if (!inserted)
        throw Error(fmt::format("{}: edge {}-{} is used in the same direction by faces {} and {}: the mesh is not "
                                "consistently oriented (or an edge has more than two faces)",
                                source, p, q, it->second, f));
    }
  }
  for (const auto& [edge, face] : directed)
    if (!directed.count({edge.second, edge.first}))
      throw Error(fmt::format("{}: edge {}-{} of face {} has no neighbouring face: the mesh is not closed", source,
                              edge.first, edge.second, face));
  const double volume = signed_volume(m);
  if (!(volume > 0))
    throw Error(fmt::format("{}: mesh '{}' encloses volume {} m^3: its faces must be counter-clockwise seen from "
                            "outside",
                            source, m.name, volume));
}

namespace {
// The word on a line of its own (blanks and a CR around it allowed): assimp reads on forever
// past "end_header" inside another line as much as past none at all (fuzz_mesh_files).
bool has_end_header_line(const std::string& bytes) {
  constexpr std::string_view kWord = "end_header", kBlanks = " \t\r";
  for (size_t at = bytes.find(kWord); at != std::string::npos; at = bytes.find(kWord, at + 1)) {
    const size_t begin = bytes.find_last_not_of(kBlanks, at == 0 ? std::string::npos : at - 1);
    const size_t end = bytes.find_first_not_of(kBlanks, at + kWord.size());
    const bool starts_line = at == 0 || begin == std::string::npos || bytes[begin] == '\n';
    const bool ends_line = end == std::string::npos || bytes[end] == '\n';
    if (starts_line && ends_line) return true;
  }
  return false;
}
}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, double scale) {
  if (!std::filesystem::is_regular_file(file)) throw Error(fmt::format("{}: no such file", file.string()));
  if (!(scale > 0) || !std::isfinite(scale)) throw Error(fmt::format("{}: scale must be positive", file.string()));
  // Debian 12's assimp (5.2) reads a PLY whose header never ends forever (fuzz/README.md): such a
  // file is refused before assimp sees it. assimp takes a file for PLY by its extension or its
  // leading "ply".
  const std::string bytes = io::read_file(file);
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if ((extension == ".ply" || bytes.compare(0, 3, "ply") == 0) && !has_end_header_line(bytes))
    throw Error(fmt::format("{}: cannot read a mesh: a PLY header must end with an 'end_header' line", file.string()));
  Assimp::Importer importer;
  // Keep normals and UVs out of vertex identity, so that seams do not split the surface.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS | aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* read = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (read) {
    // Debian 12's assimp PLY importer can leave faces without corners in a mesh it flags as
    // polygons, and its triangulation then aborts the process on an assertion (fuzz_mesh_files):
    // such faces are an error, and the flags are recomputed from the faces before post-processing.
    for (unsigned mi = 0; mi < read->mNumMeshes; ++mi) {
      aiMesh* mesh = read->mMeshes[mi];
      mesh->mPrimitiveTypes = 0;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const unsigned n = mesh->mFaces[f].mNumIndices;
        if (n == 0) throw Error(fmt::format("{}: cannot read a mesh: face {} has no vertices", file.string(), f));
        mesh->mPrimitiveTypes |= n == 1   ? aiPrimitiveType_POINT
                                 : n == 2 ? aiPrimitiveType_LINE
                                 : n == 3 ? aiPrimitiveType_TRIANGLE
                                          : aiPrimitiveType_POLYGON;
      }
    }
  }
  const aiScene* scene =
      read ? importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices |
                                          aiProcess_PreTransformVertices | aiProcess_FindDegenerates | aiProcess_SortByPType)
           : nullptr;
  if (!scene || !scene->HasMeshes())
    throw Error(fmt::format("{}: cannot read a mesh: {}", file.string(), importer.GetErrorString()));
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // points and lines
    const int base = static_cast<int>(vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      vertices.emplace_back(scale * mesh->mVertices[v].x, scale * mesh->mVertices[v].y, scale * mesh->mVertices[v].z);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      faces.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                         base + static_cast<int>(face.mIndices[2]));
    }
  }
  // Meshes of one scene can repeat boundary vertices; weld exact duplicates.
  std::map<std::tuple<double, double, double>, int> index;
  std::vector<int> remap(vertices.size());
  TriangleMesh out;
  out.name = file.stem().string();
  std::vector<Eigen::Vector3d> unique;
  for (size_t i = 0; i < vertices.size(); ++i) {
    auto [it, inserted] = index.emplace(std::tuple{vertices[i].x(), vertices[i].y(), vertices[i].z()},
                                        static_cast<int>(unique.size()));
    if (inserted) unique.push_back(vertices[i]);
    remap[i] = it->second;
  }
  out.vertices.resize(static_cast<Eigen::Index>(unique.size()), 3);
  for (size_t i = 0; i < unique.size(); ++i) out.vertices.row(static_cast<Eigen::Index>(i)) = unique[i].transpose();
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) out.faces(static_cast<Eigen::Index>(f), k) = remap[static_cast<size_t>(faces[f](k))];
  check_closed_mesh(out, file.string());
  return out;
}

BottleGeometry bottle_geometry(const std::string& bottle, const std::filesystem::path& bottles_yaml) {
  // The papers number their bottles 1..5; the tracked bottles of the robot experiments are the
  // first entries of bottles.yaml. bottle1..3 are the three robot bottles (64, 68, 69), 4 and 5
  // the next two listed (72, 73) -- an assumption, the papers do not say (see README).
  static const std::map<std::string, std::string> paper_to_robot = {
      {"bottle1", "bottle64"}, {"bottle2", "bottle68"}, {"bottle3", "bottle69"},
      {"bottle4", "bottle72"}, {"bottle5", "bottle73"}};
  const auto alias = paper_to_robot.find(bottle);
  const std::string key = alias == paper_to_robot.end() ? bottle : alias->second;
  const YAML::Node root = io::read_yaml(bottles_yaml);
  const YAML::Node entry = root[key];
  if (!entry) throw Error(fmt::format("{}: no bottle '{}'", bottles_yaml.string(), key));
  BottleGeometry g;
  g.name = bottle;
  try {
    g.cap_height = entry["cap_height"].as<double>();
    const double grasp_z = entry["grasp_offset"][2].as<double>();
    // The grasp planner grasps the cap at mid height: the body ends half a cap below.
    g.body_height = grasp_z - g.cap_height / 2;
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}: bottle '{}': needs cap_height and grasp_offset [x, y, z]: {}", bottles_yaml.string(),
                            key, e.what()));
  }
  if (!(g.cap_height > 0) || !(g.body_height > 0))
    throw Error(fmt::format("{}: bottle '{}' has a non-positive cap or body height", bottles_yaml.string(), key));
  return g;
}

TriangleMesh closed_cylinder(const std::string& name, double radius, double z0, double height, int segments, int rings,
                             int cap_rings) {
  if (segments < 3 || rings < 1 || cap_rings < 1 || !(radius > 0) || !(height > 0))
    throw Error(fmt::format("closed_cylinder '{}': bad parameters", name));
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  auto ring = [&](double r, double z) {
    const int first = static_cast<int>(v.size());
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * kPi * j / segments;
      v.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    return first;
  };
  // Quads between two rings, split into triangles (a, b, c), (a, c, d) with a = lower[j],
  // b = lower[j+1], c = upper[j+1], d = upper[j]; `flip` reverses the winding.
  auto band = [&](int lower, int upper, bool flip) {
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      const int a = lower + j, b = lower + jn, c = upper + jn, d = upper + j;
      if (!flip) {
        f.emplace_back(a, b, c);
        f.emplace_back(a, c, d);
      } else {
        f.emplace_back(a, c, b);
        f.emplace_back(a, d, c);
      }
    }
  };
  std::vector<int> side;
  for (int k = 0; k <= rings; ++k) side.push_back(ring(radius, z0 + height * k / rings));
  for (int k = 0; k < rings; ++k) band(side[static_cast<size_t>(k)], side[static_cast<size_t>(k) + 1], false);
  // End discs: concentric rings inwards, then a centre fan. The top faces +z, the bottom -z.
  auto disc = [&](int outer, double z, bool top) {
    int previous = outer;
    for (int i = 1; i < cap_rings; ++i) {
      const int inner = ring(radius * (1.0 - static_cast<double>(i) / cap_rings), z);
      band(previous, inner, !top);
      previous = inner;
    }
    const int centre = static_cast<int>(v.size());
    v.emplace_back(0, 0, z);
    for (int j = 0; j < segments; ++j) {
      const int a = previous + j, b = previous + (j + 1) % segments;
      if (top) f.emplace_back(a, b, centre);
      else f.emplace_back(a, centre, b);
    }
  };
  disc(side.back(), z0 + height, true);
  disc(side.front(), z0, false);
  TriangleMesh m;
  m.name = name;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.faces.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

TriangleMesh lid_mesh(const BottleGeometry& g, int segments) {
  // About 5 mm between vertices over the lid, where the hand acts.
  const int rings = std::max(2, static_cast<int>(std::ceil(g.cap_height / 0.005)));
  const int cap_rings = std::max(2, static_cast<int>(std::ceil(g.cap_radius / 0.005)));
  return closed_cylinder(g.name + "_lid", g.cap_radius, 0.0, g.cap_height, segments, rings, cap_rings);
}

TriangleMesh bottle_body_mesh(const BottleGeometry& g, int segments) {
  const int rings = std::max(2, static_cast<int>(std::ceil(g.body_height / 0.01)));
  return closed_cylinder(g.name + "_bottle", g.body_radius, 0.0, g.body_height, segments, rings, 3);
}

}  // namespace pipeline::glove
