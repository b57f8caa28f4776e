// Cubic B-spline interpolation of joint via points (mirroring paper, section 3.3, "Discontinuity
// in robot action space"). The interpolant through via points at given times with simple knots
// at those times is the C2 piecewise cubic; it is computed in its piecewise-polynomial form,
// with clamped ends (zero velocity where the robot starts and stops).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace pipeline::baxter {

class CubicSpline {
 public:
  // times strictly increasing, one row of `points` per time. Zero end velocities.
  CubicSpline(std::vector<double> times, Eigen::MatrixXd points);
  Eigen::VectorXd position(double t) const;
  Eigen::VectorXd velocity(double t) const;
  Eigen::VectorXd acceleration(double t) const;
  double start() const { return t_.front(); }
  double end() const { return t_.back(); }

 private:
  size_t segment(double t) const;
  std::vector<double> t_;
  Eigen::MatrixXd y_;  // via points
  Eigen::MatrixXd m_;  // second derivatives at the via points
};

}  // namespace pipeline::baxter
