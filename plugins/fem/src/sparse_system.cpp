#include "sparse_system.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <algorithm>

namespace pipeline::fem {

namespace {

int offset_of(const Eigen::SparseMatrix<double>& m, int row, int col) {
  const int* inner = m.innerIndexPtr();
  const int begin = m.outerIndexPtr()[col], end = m.outerIndexPtr()[col + 1];
  const int* at = std::lower_bound(inner + begin, inner + end, row);
  if (at == inner + end || *at != row)
    throw Error(fmt::format("sparse system: entry ({}, {}) is outside the sparsity pattern", row, col));
  return static_cast<int>(at - inner);
}

}  // namespace

SparseSystem::SparseSystem(const Eigen::MatrixX4i& tets, Eigen::Index vertex_count, std::vector<int> free_index)
    : tets_(tets), free_index_(std::move(free_index)) {
  const int n_free = static_cast<int>(std::count_if(free_index_.begin(), free_index_.end(), [](int i) { return i >= 0; }));
  std::vector<Eigen::Triplet<double>> pattern;
  pattern.reserve(static_cast<size_t>(tets_.rows()) * 78 + static_cast<size_t>(vertex_count) * 6);
  auto dof = [&](Eigen::Index t, int local) { return free_index_[static_cast<size_t>(3 * tets_(t, local / 3) + local % 3)]; };
  for (Eigen::Index t = 0; t < tets_.rows(); ++t)
    for (int c = 0; c < 12; ++c)
      for (int r = 0; r < 12; ++r) {
        const int row = dof(t, r), col = dof(t, c);
        if (row >= 0 && col >= 0 && row >= col) pattern.emplace_back(row, col, 0.0);
      }
  // Vertex blocks (contact) of vertices in no tet still need their diagonal.
  for (Eigen::Index v = 0; v < vertex_count; ++v)
    for (int c = 0; c < 3; ++c)
      for (int r = c; r < 3; ++r) {
        const int row = free_index_[static_cast<size_t>(3 * v + r)], col = free_index_[static_cast<size_t>(3 * v + c)];
        if (row >= 0 && col >= 0) pattern.emplace_back(std::max(row, col), std::min(row, col), 0.0);
      }
  matrix_.resize(n_free, n_free);
  matrix_.setFromTriplets(pattern.begin(), pattern.end());
  matrix_.makeCompressed();

  tet_offsets_.assign(static_cast<size_t>(tets_.rows()) * 144, -1);
  for (Eigen::Index t = 0; t < tets_.rows(); ++t)
    for (int c = 0; c < 12; ++c)
      for (int r = 0; r < 12; ++r) {
        const int row = dof(t, r), col = dof(t, c);
        if (row >= 0 && col >= 0 && row >= col)
          tet_offsets_[static_cast<size_t>(t) * 144 + static_cast<size_t>(12 * c + r)] = offset_of(matrix_, row, col);
      }
  vertex_offsets_.assign(static_cast<size_t>(vertex_count) * 9, -1);
  for (Eigen::Index v = 0; v < vertex_count; ++v)
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) {
        const int row = free_index_[static_cast<size_t>(3 * v + r)], col = free_index_[static_cast<size_t>(3 * v + c)];
        if (row >= 0 && col >= 0 && row >= col)
          vertex_offsets_[static_cast<size_t>(v) * 9 + static_cast<size_t>(3 * c + r)] = offset_of(matrix_, row, col);
      }
  coupling_ = Eigen::VectorXd::Zero(n_free);
}

void SparseSystem::begin(const Eigen::VectorXd* prescribed_increment) {
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
  coupling_.setZero();
  increment_ = prescribed_increment;
}

void SparseSystem::add_tet(Eigen::Index t, const Eigen::Matrix<double, 12, 12>& K) {
  double* values = matrix_.valuePtr();
  const int* offsets = &tet_offsets_[static_cast<size_t>(t) * 144];
  for (int c = 0; c < 12; ++c)
    for (int r = 0; r < 12; ++r)
      if (offsets[12 * c + r] >= 0) values[offsets[12 * c + r]] += K(r, c);
  if (!increment_) return;
  for (int c = 0; c < 12; ++c) {
    const auto col_dof = static_cast<size_t>(3 * tets_(t, c / 3) + c % 3);
    if (free_index_[col_dof] >= 0) continue;
    const double delta = (*increment_)(static_cast<Eigen::Index>(col_dof));
    if (delta == 0) continue;
    for (int r = 0; r < 12; ++r) {
      const int row = free_index_[static_cast<size_t>(3 * tets_(t, r / 3) + r % 3)];
      if (row >= 0) coupling_(row) += K(r, c) * delta;
    }
  }
}

void SparseSystem::add_vertex(Eigen::Index v, const Eigen::Matrix3d& K) {
  double* values = matrix_.valuePtr();
  const int* offsets = &vertex_offsets_[static_cast<size_t>(v) * 9];
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (offsets[3 * c + r] >= 0) values[offsets[3 * c + r]] += K(r, c);
  if (!increment_) return;
  for (int c = 0; c < 3; ++c) {
    const auto col_dof = static_cast<size_t>(3 * v + c);
    if (free_index_[col_dof] >= 0 || (*increment_)(static_cast<Eigen::Index>(col_dof)) == 0) continue;
    for (int r = 0; r < 3; ++r) {
      const int row = free_index_[static_cast<size_t>(3 * v + r)];
      if (row >= 0) coupling_(row) += K(r, c) * (*increment_)(static_cast<Eigen::Index>(col_dof));
    }
  }
}

void SparseSystem::add_pair(Eigen::Index a, Eigen::Index b, const Eigen::Matrix3d& K) {
  double* values = matrix_.valuePtr();
  // Entry (r of a, c of b) is K(r, c); its mirror (c of b, r of a) is the same number, and the
  // lower triangle keeps whichever of the two lies below the diagonal.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      const auto row_dof = static_cast<size_t>(3 * a + r), col_dof = static_cast<size_t>(3 * b + c);
      const int row = free_index_[row_dof], col = free_index_[col_dof];
      if (row >= 0 && col >= 0) {
        values[offset_of(matrix_, std::max(row, col), std::min(row, col))] += K(r, c);
      } else if (increment_ && row >= 0) {
        coupling_(row) += K(r, c) * (*increment_)(static_cast<Eigen::Index>(col_dof));
      } else if (increment_ && col >= 0) {
        coupling_(col) += K(r, c) * (*increment_)(static_cast<Eigen::Index>(row_dof));
      }
    }
}

}  // namespace pipeline::fem
