// The Newton matrix restricted to the free degrees of freedom, assembled into a fixed sparsity
// pattern (the lower triangle, as CHOLMOD reads it) whose entry offsets are computed once, so
// that each Newton iteration only adds numbers. Also gathers K_FD * delta_D, the coupling of a
// prescribed boundary increment into the free equations.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace pipeline::fem {

class SparseSystem {
 public:
  // `free_index[d]` is the free equation of degree of freedom d, or -1 if d is prescribed.
  SparseSystem(const Eigen::MatrixX4i& tets, Eigen::Index vertex_count, std::vector<int> free_index);

  Eigen::Index free_count() const { return matrix_.rows(); }
  const std::vector<int>& free_index() const { return free_index_; }

  // Zeroes the matrix and the coupling vector; `prescribed_increment` (all dofs, zero on free
  // ones) is what add_tet multiplies the free-prescribed blocks by.
  void begin(const Eigen::VectorXd* prescribed_increment);
  void add_tet(Eigen::Index t, const Eigen::Matrix<double, 12, 12>& K);
  void add_vertex(Eigen::Index v, const Eigen::Matrix3d& K);
  // Adds K to the block of rows of vertex a and columns of vertex b (a != b) and K^T to its mirror
  // image; a and b must share a tet (contact points on a boundary triangle do).
  void add_pair(Eigen::Index a, Eigen::Index b, const Eigen::Matrix3d& K);

  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }
  // K_FD * delta_D on the free equations.
  const Eigen::VectorXd& coupling() const { return coupling_; }

 private:
  Eigen::MatrixX4i tets_;
  std::vector<int> free_index_;
  Eigen::SparseMatrix<double> matrix_;  // lower triangle, column-major
  std::vector<int> tet_offsets_;        // 144 per tet: value offset, -1 if not stored
  std::vector<int> vertex_offsets_;     // 9 per vertex
  Eigen::VectorXd coupling_;
  const Eigen::VectorXd* increment_ = nullptr;
};

}  // namespace pipeline::fem
