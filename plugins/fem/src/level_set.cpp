#include "level_set.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <cmath>
#include <mutex>
#include <vector>

namespace pipeline::fem {

struct LevelSet::Impl {
  openvdb::DoubleGrid::Ptr grid;
  // Beyond this box every voxel the interpolation reads is the background value (the band plus
  // two voxels of margin), so a point there is answered without touching the tree: most contact
  // points are far from every obstacle.
  Eigen::Vector3d lo, hi;
  double background = 0;
};

LevelSet::LevelSet(const Eigen::MatrixX3d& vertices, const Eigen::MatrixX3i& faces, double voxel_size,
                   double half_band)
    : impl_(std::make_unique<Impl>()), voxel_size_(voxel_size), half_band_(half_band) {
  static std::once_flag initialised;
  std::call_once(initialised, [] { openvdb::initialize(); });
  if (!(voxel_size > 0) || !(half_band >= 2 * voxel_size))
    throw Error(fmt::format("level set: voxel size {} m must be positive and the half band {} m at least two voxels",
                            voxel_size, half_band));
  if (faces.rows() == 0) throw Error("level set: the obstacle mesh has no triangles");
  std::vector<openvdb::Vec3s> points;
  points.reserve(static_cast<size_t>(vertices.rows()));
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    points.emplace_back(static_cast<float>(vertices(v, 0)), static_cast<float>(vertices(v, 1)),
                        static_cast<float>(vertices(v, 2)));
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(static_cast<size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) < 0 || faces(f, k) >= vertices.rows())
        throw Error(fmt::format("level set: triangle {} uses vertex {} of {}", f, faces(f, k), vertices.rows()));
    triangles.emplace_back(static_cast<openvdb::Index32>(faces(f, 0)), static_cast<openvdb::Index32>(faces(f, 1)),
                           static_cast<openvdb::Index32>(faces(f, 2)));
  }
  auto transform = openvdb::math::Transform::createLinearTransform(voxel_size);
  impl_->grid = openvdb::tools::meshToLevelSet<openvdb::DoubleGrid>(*transform, points, triangles,
                                                                    static_cast<float>(half_band / voxel_size));
  impl_->background = impl_->grid->background();
  const double margin = half_band + 2 * voxel_size;
  impl_->lo = vertices.colwise().minCoeff().transpose().array() - margin;
  impl_->hi = vertices.colwise().maxCoeff().transpose().array() + margin;
}

LevelSet::~LevelSet() = default;
LevelSet::LevelSet(LevelSet&&) noexcept = default;
LevelSet& LevelSet::operator=(LevelSet&&) noexcept = default;

double LevelSet::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  if ((p.array() < impl_->lo.array()).any() || (p.array() > impl_->hi.array()).any()) {
    if (gradient) gradient->setZero();
    return impl_->background;
  }
  // Voxel centres sit at integer index coordinates (OpenVDB's cell-centred convention).
  const Eigen::Vector3d q = p / voxel_size_;
  const Eigen::Vector3d base = q.array().floor();
  const Eigen::Vector3d f = q - base;
  const openvdb::Coord c0(static_cast<int>(base.x()), static_cast<int>(base.y()), static_cast<int>(base.z()));
  auto accessor = impl_->grid->getConstAccessor();
  double v[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) v[i][j][k] = accessor.getValue(c0.offsetBy(i, j, k));
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  // Interpolate along z, then y, then x, keeping the partial derivatives.
  double vz[2][2], dz[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      vz[i][j] = lerp(v[i][j][0], v[i][j][1], f.z());
      dz[i][j] = v[i][j][1] - v[i][j][0];
    }
  const double vy0 = lerp(vz[0][0], vz[0][1], f.y()), vy1 = lerp(vz[1][0], vz[1][1], f.y());
  const double value = lerp(vy0, vy1, f.x());
  if (gradient) {
    const double ddx = vy1 - vy0;
    const double ddy = lerp(vz[0][1] - vz[0][0], vz[1][1] - vz[1][0], f.x());
    const double ddz = lerp(lerp(dz[0][0], dz[0][1], f.y()), lerp(dz[1][0], dz[1][1], f.y()), f.x());
    *gradient = Eigen::Vector3d(ddx, ddy, ddz) / voxel_size_;
  }
  return value;
}

}  // namespace pipeline::fem
