#include "surface_check.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <vector>

namespace pipeline::fem {

namespace {

// Whether segment [p, q] meets triangle (a, b, c), touching included (Moeller-Trumbore). Only
// triangles sharing no vertex are tested, and those must not even touch.
bool segment_crosses_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, const Eigen::Vector3d& c, double eps) {
  const Eigen::Vector3d dir = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < eps * dir.norm() * e1.norm() * e2.norm()) return false;  // parallel or coplanar
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  if (u < -eps || u > 1 + eps) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * dir.dot(qv);
  if (v < -eps || u + v > 1 + eps) return false;
  const double t = inv * e2.dot(qv);
  return t >= -eps && t <= 1 + eps;
}

bool triangles_intersect(const Eigen::Matrix3d& t1, const Eigen::Matrix3d& t2, double eps) {
  // Two non-coplanar triangles intersect along a segment whose end points lie on edges, so some
  // edge of one crosses the other.
  for (int i = 0; i < 3; ++i) {
    if (segment_crosses_triangle(t1.col(i), t1.col((i + 1) % 3), t2.col(0), t2.col(1), t2.col(2), eps)) return true;
    if (segment_crosses_triangle(t2.col(i), t2.col((i + 1) % 3), t1.col(0), t1.col(1), t1.col(2), eps)) return true;
  }
  return false;
}

void check_self_intersections(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces,
                              const std::string& name) {
  const Eigen::Index m = faces.rows();
  const Eigen::Vector3d lo = vertices.colwise().minCoeff(), hi = vertices.colwise().maxCoeff();
  // A uniform grid with about one triangle per cell; candidate pairs share a cell.
  const double extent = (hi - lo).maxCoeff();
  const int cells = std::max(1, std::min(256, static_cast<int>(std::cbrt(static_cast<double>(m)))));
  const double h = extent / cells * (1 + 1e-9) + 1e-300;
  auto cell_of = [&](double x, int axis) {
    return std::clamp(static_cast<int>((x - lo(axis)) / h), 0, cells - 1);
  };
  std::unordered_map<long long, std::vector<int>> grid;
  std::vector<Eigen::Matrix3d> tri(static_cast<size_t>(m));
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) tri[static_cast<size_t>(f)].col(k) = vertices.row(faces(f, k)).transpose();
    const Eigen::Vector3d a = tri[static_cast<size_t>(f)].rowwise().minCoeff();
    const Eigen::Vector3d b = tri[static_cast<size_t>(f)].rowwise().maxCoeff();
    for (int i = cell_of(a.x(), 0); i <= cell_of(b.x(), 0); ++i)
      for (int j = cell_of(a.y(), 1); j <= cell_of(b.y(), 1); ++j)
        for (int k = cell_of(a.z(), 2); k <= cell_of(b.z(), 2); ++k)
          grid[(static_cast<long long>(i) * cells + j) * cells + k].push_back(static_cast<int>(f));
  }
  const double eps = 1e-9;
  for (const auto& [cell, members] : grid) {
    for (size_t x = 0; x < members.size(); ++x)
      for (size_t y = x + 1; y < members.size(); ++y) {
        const int f = members[x], g = members[y];
        // Neighbours sharing a vertex meet there by construction; the manifold and orientation
        // checks already vouch for them.
        bool share = false;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) share = share || faces(f, i) == faces(g, j);
        if (share) continue;
        if (triangles_intersect(tri[static_cast<size_t>(f)], tri[static_cast<size_t>(g)], eps))
          throw Error(fmt::format("surface '{}' intersects itself: triangles {} ({} {} {}) and {} ({} {} {}) cross", name,
                                  std::min(f, g), faces(std::min(f, g), 0), faces(std::min(f, g), 1),
                                  faces(std::min(f, g), 2), std::max(f, g), faces(std::max(f, g), 0),
                                  faces(std::max(f, g), 1), faces(std::max(f, g), 2)));
      }
  }
}

}  // namespace

double enclosed_volume(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces) {
  double six_v = 0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = vertices.row(faces(f, 0)), b = vertices.row(faces(f, 1)), c = vertices.row(faces(f, 2));
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6;
}

void check_closed_surface(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces, const std::string& name) {
  const auto n = static_cast<int>(vertices.rows());
  if (n < 4 || faces.rows() < 4)
    throw Error(fmt::format("surface '{}' has {} vertices and {} triangles: too few to enclose a volume", name, n,
                            faces.rows()));
  if (!vertices.allFinite()) throw Error(fmt::format("surface '{}' has a non-finite vertex coordinate", name));
  const double extent = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
  // Directed edge -> triangle using it.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) < 0 || faces(f, k) >= n)
        throw Error(fmt::format("surface '{}': triangle {} uses vertex {}, but there are {} vertices", name, f,
                                faces(f, k), n));
    const Eigen::Vector3d a = vertices.row(faces(f, 0)), b = vertices.row(faces(f, 1)), c = vertices.row(faces(f, 2));
    if ((b - a).cross(c - a).norm() <= 1e-14 * extent * extent)
      throw Error(fmt::format("surface '{}': triangle {} ({} {} {}) is degenerate (zero area)", name, f, faces(f, 0),
                              faces(f, 1), faces(f, 2)));
    for (int k = 0; k < 3; ++k) {
      auto edge = std::make_pair(static_cast<int>(faces(f, k)), static_cast<int>(faces(f, (k + 1) % 3)));
      auto [it, inserted] = directed.emplace(edge, static_cast<int>(f));
      if (!inserted)
        throw Error(fmt::format(
            "surface '{}': edge {}-{} is used in the same direction by triangles {} and {} (inconsistent "
            "orientation or a non-manifold edge)",
            name, edge.first, edge.second, it->second, f));
    }
  }
  for (const auto& [edge, f] : directed)
    if (!directed.count({edge.second, edge.first}))
      throw Error(fmt::format("surface '{}' is not closed: edge {}-{} of triangle {} has no neighbour (a hole)", name,
                              edge.first, edge.second, f));
  const double volume = enclosed_volume(vertices, faces);
  if (volume <= 0)
    throw Error(fmt::format("surface '{}' faces inward (enclosed volume {:.6g} m^3); triangles must be "
                            "counter-clockwise seen from outside",
                            name, volume));
  check_self_intersections(vertices, faces, name);
}

}  // namespace pipeline::fem
