// Velostat force calibration (glove thesis, sec. 2.1.2; glove/calibration.yaml).
//
// Three laws map a sensor's divider voltage v (volts) to force F (newtons):
//   exponential (the glove firmware): F = c1 * exp(c2 * (v - bias)) when v > bias, else 0
//   logarithmic (thesis, R^2 0.9902):  W = a * ln(b * v)           (clamped at 0 below v = 1/b)
//   power       (thesis, R^2 0.9704):  W = a * v^p + c             (clamped at 0)
// The thesis fits the applied weight W in kilograms (0.1-2.0 kg loads; the power law saturates
// at 3.2), so those two laws carry a unit factor: F = g W newtons.
// Each law has an inverse (force to voltage), which the simulated demonstrator uses to write the
// voltages a real glove would log.
#pragma once

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace pipeline::glove {

enum class Law { Exponential, Logarithmic, Power };
Law parse_law(const std::string& name);  // "exponential", "logarithmic", "power"
const char* to_string(Law law);

// One sensor's law. Only the coefficients of `law` are used.
struct SensorLaw {
  Law law = Law::Exponential;
  double bias = 0, c1 = 0, c2 = 0;  // exponential
  double a = 0, b = 0;              // logarithmic
  double pa = 0, p = 0, pc = 0;     // power: F = pa * v^p + pc
  double newtons_per_unit = 1.0;    // 9.80665 for laws fitted in kilograms
  // The forces (N) the law was fitted on; outside them it extrapolates. The thesis' two laws were
  // fitted on 0.1-2.0 kg loads; the firmware's fit range is not stated (the whole half-line).
  double fitted_min = 0, fitted_max = std::numeric_limits<double>::infinity();

  double force(double volts) const;
  // The voltage that reads `newtons`; for a force of 0, the voltage at which the law starts to
  // read force (exponential: the bias). Throws pipeline::Error when the law cannot produce it.
  double voltage(double newtons) const;
};

struct SensorInfo {
  std::string name;
  std::string link;           // hand link the sensor sits on (GloveLayout::kLinks name)
  int row = -1, col = -1;     // palm grid cell, -1 on the fingers
  SensorLaw firmware;         // its exponential calibration
};

struct GloveCalibration {
  std::vector<SensorInfo> sensors;  // 26, firmware order
  SensorLaw logarithmic;            // the thesis' single-sensor fits
  SensorLaw power;
  // The law every sensor uses under `law`: the per-sensor firmware law, or the shared thesis fit.
  SensorLaw sensor_law(size_t sensor, Law law) const;
};

// Reads glove/calibration.yaml; errors name the file and the sensor or field.
GloveCalibration load_calibration(const std::filesystem::path& file);

// frames x 26 voltages to forces. The firmware's wiring quirk (forces[24] = forces[20],
// forces[25] = forces[21]) is reproduced when `firmware_quirk` is set, as the real glove did.
Eigen::MatrixXd calibrate(const Eigen::MatrixXd& volts, const GloveCalibration& calibration, Law law,
                          bool firmware_quirk);

// The firmware law's own output (what the glove's ROS driver publishes) to newtons and back, per
// sensor by the factor calibrate() applies to that law (SensorLaw::newtons_per_unit).
Eigen::MatrixXd firmware_to_newtons(const Eigen::MatrixXd& firmware, const GloveCalibration& calibration);
Eigen::MatrixXd newtons_to_firmware(const Eigen::MatrixXd& newtons, const GloveCalibration& calibration);

// Where a recording's readings leave the range `law` was fitted on: per sensor, how many frames
// read a positive force below fitted_min or above fitted_max, and the first of them.
struct OutsideFit {
  size_t sensor = 0;
  Eigen::Index frames = 0, first_frame = -1;
  double first_force = 0;  // N
};
std::vector<OutsideFit> outside_fit(const Eigen::MatrixXd& forces, const GloveCalibration& calibration, Law law);

// A least-squares refit of one law from (force, voltage) pairs, with its coefficient of
// determination R^2 = 1 - SS_res / SS_tot on the forces.
struct LawFit {
  SensorLaw law;
  double r_squared = 0;
  double rmse = 0;      // newtons
  int iterations = 0;   // Gauss-Newton iterations (0 for closed-form fits)
};
// Logarithmic: linear in (a, a ln b) -> closed form. Exponential: log-linear start, then
// Gauss-Newton on the forces with a fixed bias. Power: Gauss-Newton on (pa, p, pc) from a
// grid-searched start. Throws pipeline::Error with fewer points than coefficients or bad data.
LawFit fit_law(Law law, const Eigen::VectorXd& volts, const Eigen::VectorXd& newtons, double bias = 0,
               int max_iterations = 200);

}  // namespace pipeline::glove
