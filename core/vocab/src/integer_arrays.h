// Integer arrays (indices, labels, next states) that the vocabulary's codecs store as float64
// .npy, exact below 2^53. Reading one back checks every entry: a NaN or an out-of-range value
// cast to int is undefined behaviour (fuzz_value_codecs found it, fuzz/README.md).
#pragma once

#include <Eigen/Core>

#include <string>

namespace pipeline {
inline namespace v0 {
namespace vocab {

// Throws pipeline::Error naming `where`, the row and the column of an entry that is not an
// integer in int's range.
Eigen::MatrixXi integer_array(const Eigen::MatrixXd& m, const std::string& where);

}  // namespace vocab
}  // namespace v0
}  // namespace pipeline
