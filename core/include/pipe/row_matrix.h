// The storage order of frames x vertices data (VertexForces and its consumers), and its .npy form.
#pragma once

#include <Eigen/Core>

#include <filesystem>

namespace pipeline {
inline namespace v0 {

// One frame is one contiguous row: the order of a C-order .npy and of the point sets clustering
// fits, so reading, stacking and fitting copy it without transposing.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace io {
// As io::read_npy (<pipe/io.h>: every dtype, either order), into row-major storage: a C-order
// float64 file is copied from the memory map row by row, not transposed.
RowMatrix read_npy_rows(const std::filesystem::path& path);
// C order, float64: the matrix's own bytes, no transposed copy.
void write_npy_rows(const std::filesystem::path& path, const RowMatrix& m);
}  // namespace io

}  // namespace v0
}  // namespace pipeline
