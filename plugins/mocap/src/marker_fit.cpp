#include "marker_fit.h"

#include <pipe/error.h>

#include <Eigen/SVD>

#include <cmath>

namespace pipeline::mocap {

std::optional<Eigen::Isometry3d> fit_rigid_motion(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& current,
                                                  double min_spread) {
  if (reference.cols() != current.cols()) throw Error("fit_rigid_motion: reference and current marker counts differ");
  if (reference.cols() < 3) return std::nullopt;
  const Eigen::Vector3d a = reference.rowwise().mean(), b = current.rowwise().mean();
  const Eigen::Matrix3Xd p = reference.colwise() - a, q = current.colwise() - b;
  // p's singular values are the square roots of those of p p^T: a 3 x 3 SVD, where Eigen's
  // dynamic-size SVD of p took this file 15 s to compile.
  const Eigen::JacobiSVD<Eigen::Matrix3d> spread(p * p.transpose());
  if (std::sqrt(spread.singularValues()(1)) < min_spread) return std::nullopt;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(q * p.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  motion.translation() = b - motion.linear() * a;
  return motion;
}

}  // namespace pipeline::mocap
