#include "shapes.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace pipeline::fem {

namespace {

struct SurfaceBuilder {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> markers;
  Surface finish() const {
    Surface s;
    s.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
    for (size_t i = 0; i < points.size(); ++i) s.vertices.row(static_cast<Eigen::Index>(i)) = points[i];
    s.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    s.markers.resize(static_cast<Eigen::Index>(triangles.size()));
    for (size_t f = 0; f < triangles.size(); ++f) {
      s.faces.row(static_cast<Eigen::Index>(f)) = triangles[f];
      s.markers(static_cast<Eigen::Index>(f)) = markers[f];
    }
    return s;
  }
  // Quad a-b-c-d counter-clockwise from outside, split along the diagonal that alternates with
  // the parity so that the pattern does not bias the mesh in one direction.
  void quad(int a, int b, int c, int d, int marker, bool flip) {
    if (flip) {
      triangles.emplace_back(a, b, d);
      triangles.emplace_back(b, c, d);
    } else {
      triangles.emplace_back(a, b, c);
      triangles.emplace_back(a, c, d);
    }
    markers.push_back(marker);
    markers.push_back(marker);
  }
};

}  // namespace

Surface box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3i& divisions) {
  if (divisions.minCoeff() < 1) throw Error("box_surface: every division count must be at least 1");
  if (!((hi - lo).minCoeff() > 0)) throw Error("box_surface: the box must have positive size along every axis");
  SurfaceBuilder b;
  std::map<std::tuple<int, int, int>, int> index;
  auto point = [&](int i, int j, int k) {
    auto [it, inserted] = index.try_emplace({i, j, k}, static_cast<int>(b.points.size()));
    if (inserted) {
      Eigen::Vector3d t(static_cast<double>(i) / divisions.x(), static_cast<double>(j) / divisions.y(),
                        static_cast<double>(k) / divisions.z());
      b.points.push_back(lo + (hi - lo).cwiseProduct(t));
    }
    return it->second;
  };
  const int n[3] = {divisions.x(), divisions.y(), divisions.z()};
  // For each face: the fixed axis and side, and two in-plane axes whose cross product points out.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      if (side == 0) std::swap(u, v);
      const int marker = 2 * axis + side + 1;
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[v]; ++j) {
          auto at = [&](int di, int dj) {
            int c[3];
            c[axis] = side * n[axis];
            c[u] = i + di;
            c[v] = j + dj;
            return point(c[0], c[1], c[2]);
          };
          b.quad(at(0, 0), at(1, 0), at(1, 1), at(0, 1), marker, (i + j) % 2 == 1);
        }
    }
  return b.finish();
}

Surface cylinder_surface(double radius, double height, int segments, int layers, int rings) {
  if (!(radius > 0) || !(height > 0)) throw Error("cylinder_surface: radius and height must be positive");
  if (segments < 3 || layers < 1 || rings < 1)
    throw Error("cylinder_surface: needs at least 3 segments, 1 layer and 1 ring");
  SurfaceBuilder b;
  const double pi = std::acos(-1.0);
  auto ring_point = [&](double r, int s, double z) {
    const double a = 2 * pi * s / segments;
    b.points.emplace_back(r * std::cos(a), r * std::sin(a), z);
    return static_cast<int>(b.points.size()) - 1;
  };
  // Side: (layers + 1) rings of `segments` points.
  std::vector<std::vector<int>> side(static_cast<size_t>(layers + 1));
  for (int l = 0; l <= layers; ++l)
    for (int s = 0; s < segments; ++s) side[static_cast<size_t>(l)].push_back(ring_point(radius, s, height * l / layers));
  for (int l = 0; l < layers; ++l)
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      b.quad(side[static_cast<size_t>(l)][static_cast<size_t>(s)], side[static_cast<size_t>(l)][static_cast<size_t>(s1)],
             side[static_cast<size_t>(l + 1)][static_cast<size_t>(s1)],
             side[static_cast<size_t>(l + 1)][static_cast<size_t>(s)], 1, (l + s) % 2 == 1);
    }
  // Caps: concentric rings down to a centre point; the outer ring is the side's end ring.
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? 0.0 : height;
    const int marker = cap == 0 ? 2 : 3;
    std::vector<int> outer = side[cap == 0 ? 0 : static_cast<size_t>(layers)];
    for (int r = rings - 1; r >= 0; --r) {
      std::vector<int> inner;
      if (r > 0)
        for (int s = 0; s < segments; ++s) inner.push_back(ring_point(radius * r / rings, s, z));
      const int centre = r == 0 ? (b.points.emplace_back(0, 0, z), static_cast<int>(b.points.size()) - 1) : -1;
      for (int s = 0; s < segments; ++s) {
        const int s1 = (s + 1) % segments;
        const int o0 = outer[static_cast<size_t>(s)], o1 = outer[static_cast<size_t>(s1)];
        if (r == 0) {
          if (cap == 1) b.triangles.emplace_back(o0, o1, centre);
          else b.triangles.emplace_back(o1, o0, centre);
          b.markers.push_back(marker);
        } else {
          const int i0 = inner[static_cast<size_t>(s)], i1 = inner[static_cast<size_t>(s1)];
          if (cap == 1) b.quad(o0, o1, i1, i0, marker, (r + s) % 2 == 1);
          else b.quad(o1, o0, i0, i1, marker, (r + s) % 2 == 1);
        }
      }
      outer = inner;
    }
  }
  return b.finish();
}

}  // namespace pipeline::fem
