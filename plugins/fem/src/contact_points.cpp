#include "contact_points.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

namespace pipeline::fem {

namespace {

// A lattice point named by its vertices and reduced barycentric fractions (numerator,
// denominator), sorted by vertex, so that the same point reached from two triangles (or with two
// subdivisions) has one key; unused slots are -1.
using PointKey = std::array<long long, 9>;

PointKey key_of(const std::array<Eigen::Index, 3>& corners, const std::array<int, 3>& numerators, int s) {
  std::array<std::array<long long, 3>, 3> parts;
  int used = 0;
  for (int k = 0; k < 3; ++k) {
    if (numerators[k] == 0) continue;
    const int g = std::gcd(numerators[k], s);
    parts[used++] = {static_cast<long long>(corners[k]), numerators[k] / g, s / g};
  }
  for (int k = 1; k < used; ++k)  // at most three: insertion sort
    for (int j = k; j > 0 && parts[static_cast<size_t>(j)] < parts[static_cast<size_t>(j - 1)]; --j)
      std::swap(parts[static_cast<size_t>(j)], parts[static_cast<size_t>(j - 1)]);
  PointKey key;
  key.fill(-1);
  for (int k = 0; k < used; ++k)
    for (int j = 0; j < 3; ++j) key[static_cast<size_t>(3 * k + j)] = parts[k][j];
  return key;
}

}  // namespace

std::vector<ContactPoint> surface_contact_points(const TetMesh& mesh, double young, double dhat, double spacing) {
  if (!(dhat > 0) || !(young > 0))
    throw Error(fmt::format("contact points of '{}': dhat ({} m) and Young's modulus ({} Pa) must be positive", mesh.name,
                            dhat, young));
  std::map<PointKey, ContactPoint> points;
  for (Eigen::Index f = 0; f < mesh.boundary_faces.rows(); ++f) {
    const std::array<Eigen::Index, 3> corners = {mesh.boundary_faces(f, 0), mesh.boundary_faces(f, 1),
                                                 mesh.boundary_faces(f, 2)};
    const Eigen::Vector3d a = mesh.vertices.row(corners[0]), b = mesh.vertices.row(corners[1]),
                          c = mesh.vertices.row(corners[2]);
    const double area = (b - a).cross(c - a).norm() / 2;
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int s = spacing > 0 ? std::max(1, static_cast<int>(std::ceil(longest / spacing))) : 1;
    if (s > 1000)
      throw Error(fmt::format("contact points of '{}': spacing {} m splits triangle {} ({} m) into more than 1000^2 parts",
                              mesh.name, spacing, f, longest));
    const double share = area / (3.0 * s * s);
    // Lattice point (i, j) has barycentric numerators (s - i - j, i, j) on (a, b, c).
    auto add = [&](int i, int j) {
      const std::array<int, 3> numerators = {s - i - j, i, j};
      ContactPoint& p = points[key_of(corners, numerators, s)];
      if (p.kappa == 0) {
        int used = 0;
        for (int k = 0; k < 3; ++k)
          if (numerators[k] != 0) {
            p.vertex[static_cast<size_t>(used)] = corners[static_cast<size_t>(k)];
            p.weight(used++) = static_cast<double>(numerators[k]) / s;
          }
        for (int k = used; k < 3; ++k) p.vertex[static_cast<size_t>(k)] = p.vertex[0];
      }
      p.kappa += young * share / dhat;
    };
    for (int i = 0; i < s; ++i)
      for (int j = 0; i + j < s; ++j) {
        add(i, j), add(i + 1, j), add(i, j + 1);                               // upward sub-triangle
        if (i + j + 2 <= s) add(i + 1, j), add(i + 1, j + 1), add(i, j + 1);  // downward one
      }
  }
  std::vector<ContactPoint> out;
  out.reserve(points.size());
  for (auto& [key, p] : points)
    if (p.kappa > 0) out.push_back(p);
  return out;
}

}  // namespace pipeline::fem
