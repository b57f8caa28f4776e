#include "integer_arrays.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace pipeline {
inline namespace v0 {
namespace vocab {

Eigen::MatrixXi integer_array(const Eigen::MatrixXd& m, const std::string& where) {
  Eigen::MatrixXi out(m.rows(), m.cols());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      const double v = m(r, c);
      // The range test is false for NaN, so NaN is refused with the rest.
      if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) || v != std::floor(v))
        throw Error(fmt::format("{}: row {} column {} is not an integer ({})", where, r, c, v));
      out(r, c) = static_cast<int>(v);
    }
  return out;
}

}  // namespace vocab
}  // namespace v0
}  // namespace pipeline
