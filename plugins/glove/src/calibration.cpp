#include "calibration.h"

#include <pipe/error.h>
#include <pipe/vocab/glove.h>
#include <pipe/yaml.h>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

namespace pipeline::glove {

Law parse_law(const std::string& name) {
  if (name == "exponential") return Law::Exponential;
  if (name == "logarithmic") return Law::Logarithmic;
  if (name == "power") return Law::Power;
  throw Error(fmt::format("unknown calibration law '{}' (expected exponential, logarithmic or power)", name));
}

const char* to_string(Law law) {
  switch (law) {
    case Law::Exponential: return "exponential";
    case Law::Logarithmic: return "logarithmic";
    case Law::Power: return "power";
  }
  return "?";
}

double SensorLaw::force(double v) const {
  double raw = 0.0;
  switch (law) {
    case Law::Exponential: raw = v > bias ? c1 * std::exp(c2 * (v - bias)) : 0.0; break;
    case Law::Logarithmic: raw = b * v > 1.0 ? a * std::log(b * v) : 0.0; break;
    case Law::Power: raw = v > 0 ? std::max(0.0, pa * std::pow(v, p) + pc) : 0.0; break;
  }
  return newtons_per_unit * raw;
}

double SensorLaw::voltage(double newtons) const {
  if (!std::isfinite(newtons)) throw Error(fmt::format("cannot invert a calibration law at force {}", newtons));
  const double f = newtons / newtons_per_unit;
  switch (law) {
    case Law::Exponential:
      // Just above the bias the law jumps from 0 to c1: forces in between are the sensor's dead
      // band and read as whichever end is nearer.
      if (f < 0.5 * c1) return bias;
      if (f <= c1) return bias + 1e-12;
      return bias + std::log(f / c1) / c2;
    case Law::Logarithmic:
      return std::exp(std::max(f, 0.0) / a) / b;
    case Law::Power: {
      const double ratio = (std::max(f, 0.0) - pc) / pa;
      if (!(ratio > 0))
        throw Error(fmt::format("the power law W = {} v^{} + {} cannot read {} N", pa, p, pc, newtons));
      return std::pow(ratio, 1.0 / p);
    }
  }
  return 0.0;
}

SensorLaw GloveCalibration::sensor_law(size_t sensor, Law law) const {
  if (sensor >= sensors.size()) throw Error(fmt::format("no force sensor {}", sensor));
  switch (law) {
    case Law::Exponential: return sensors[sensor].firmware;
    case Law::Logarithmic: return logarithmic;
    case Law::Power: return power;
  }
  return sensors[sensor].firmware;
}

namespace {

constexpr double kStandardGravity = 9.80665;  // N per kilogram-force

double number(const YAML::Node& node, const char* key, const std::string& where) {
  const YAML::Node value = node[key];
  if (!value) throw Error(fmt::format("{}: missing field '{}'", where, key));
  try {
    const double x = value.as<double>();
    if (!std::isfinite(x)) throw Error(fmt::format("{}: field '{}' is not finite", where, key));
    return x;
  } catch (const YAML::Exception&) {
    throw Error(fmt::format("{}: field '{}' is not a number", where, key));
  }
}

// Newtons per unit of the firmware law's output. The file's optional `firmware_unit` says it;
// without it the law gives grams-force, whatever the comments of the authors' file and the glove
// driver's README say (newtons): the real recordings' force columns
// (openbottle/human/*_windows.mat), which are that law's output, read up to 1402 on one sensor
// and 2300-3600 summed over the palm in a push, which are 14 N and 22-35 N in grams (the wrist's
// tens of newtons) and impossible in newtons; their smallest non-zero values sit just above c1,
// so c1 is the law's floor in the same unit; and the thesis calibrated the sensors with 0.1-2.0 kg
// weights (sec. 2.1.2), a range the law's output spans in grams.
double firmware_newtons_per_unit(const YAML::Node& root, const std::string& name) {
  const YAML::Node unit = root["firmware_unit"];
  if (!unit) return kStandardGravity / 1000;
  const std::string u = unit.IsScalar() ? unit.as<std::string>() : "";
  if (u == "gram-force") return kStandardGravity / 1000;
  if (u == "newton") return 1.0;
  throw Error(fmt::format("{}:{}: field 'firmware_unit' is '{}'; expected 'gram-force' or 'newton'", name,
                          unit.Mark().line + 1, u));
}

}  // namespace

GloveCalibration load_calibration(const std::filesystem::path& file) {
  const YAML::Node root = io::read_yaml(file);
  const std::string name = file.string();
  if (root["law"] && root["law"].as<std::string>() != "exponential")
    throw Error(fmt::format("{}: field 'law' is '{}', only the firmware's exponential law is known", name,
                            root["law"].as<std::string>()));
  const double firmware_newtons = firmware_newtons_per_unit(root, name);
  const YAML::Node sensors = root["sensors"];
  if (!sensors || !sensors.IsSequence()) throw Error(fmt::format("{}: missing list 'sensors'", name));
  if (sensors.size() != static_cast<size_t>(GloveLayout::kForceSensors))
    throw Error(fmt::format("{}: 'sensors' has {} entries, expected {}", name, sensors.size(), GloveLayout::kForceSensors));
  GloveCalibration cal;
  for (size_t i = 0; i < sensors.size(); ++i) {
    const YAML::Node s = sensors[i];
    const std::string where = fmt::format("{}: sensors[{}]", name, i);
    SensorInfo info;
    if (!s["name"] || !s["link"]) throw Error(where + ": missing 'name' or 'link'");
    info.name = s["name"].as<std::string>();
    info.link = s["link"].as<std::string>();
    if (s["cell"]) {
      if (!s["cell"].IsSequence() || s["cell"].size() != 2) throw Error(where + ": 'cell' must be [row, col]");
      info.row = s["cell"][0].as<int>();
      info.col = s["cell"][1].as<int>();
    }
    info.firmware.law = Law::Exponential;
    info.firmware.newtons_per_unit = firmware_newtons;
    info.firmware.bias = number(s, "bias", where);
    info.firmware.c1 = number(s, "c1", where);
    info.firmware.c2 = number(s, "c2", where);
    if (info.firmware.c1 <= 0 || info.firmware.c2 <= 0) throw Error(where + ": c1 and c2 must be positive");
    cal.sensors.push_back(info);
  }
  const YAML::Node alt = root["alternative_laws"];
  if (!alt || !alt["logarithmic"] || !alt["power"])
    throw Error(fmt::format("{}: missing 'alternative_laws' (logarithmic and power)", name));
  cal.logarithmic.law = Law::Logarithmic;
  cal.logarithmic.a = number(alt["logarithmic"], "a", name + ": alternative_laws.logarithmic");
  cal.logarithmic.b = number(alt["logarithmic"], "b", name + ": alternative_laws.logarithmic");
  cal.power.law = Law::Power;
  cal.power.pa = number(alt["power"], "a", name + ": alternative_laws.power");
  cal.power.p = number(alt["power"], "p", name + ": alternative_laws.power");
  cal.power.pc = number(alt["power"], "c", name + ": alternative_laws.power");
  cal.logarithmic.newtons_per_unit = cal.power.newtons_per_unit = kStandardGravity;
  // The thesis fitted both on a 2 x 2 cm patch under 0.1-2.0 kg (sec. 2.1.2; calibration.yaml).
  cal.logarithmic.fitted_min = cal.power.fitted_min = 0.1 * kStandardGravity;
  cal.logarithmic.fitted_max = cal.power.fitted_max = 2.0 * kStandardGravity;
  return cal;
}

std::vector<OutsideFit> outside_fit(const Eigen::MatrixXd& forces, const GloveCalibration& calibration, Law law) {
  std::vector<OutsideFit> out;
  for (Eigen::Index s = 0; s < forces.cols(); ++s) {
    const SensorLaw sensor = calibration.sensor_law(static_cast<size_t>(s), law);
    OutsideFit o;
    o.sensor = static_cast<size_t>(s);
    for (Eigen::Index t = 0; t < forces.rows(); ++t) {
      const double f = forces(t, s);
      if (f > 0 && (f < sensor.fitted_min || f > sensor.fitted_max)) {
        if (o.frames++ == 0) o.first_frame = t, o.first_force = f;
      }
    }
    if (o.frames > 0) out.push_back(o);
  }
  return out;
}

Eigen::MatrixXd calibrate(const Eigen::MatrixXd& volts, const GloveCalibration& calibration, Law law,
                          bool firmware_quirk) {
  if (volts.cols() != GloveLayout::kForceSensors)
    throw Error(fmt::format("calibrate: {} voltage columns, expected {}", volts.cols(), GloveLayout::kForceSensors));
  Eigen::MatrixXd forces(volts.rows(), volts.cols());
  for (Eigen::Index s = 0; s < volts.cols(); ++s) {
    const SensorLaw sensor = calibration.sensor_law(static_cast<size_t>(s), law);
    for (Eigen::Index t = 0; t < volts.rows(); ++t) forces(t, s) = sensor.force(volts(t, s));
  }
  if (firmware_quirk) {
    forces.col(24) = forces.col(20);
    forces.col(25) = forces.col(21);
  }
  return forces;
}

namespace {
Eigen::MatrixXd scale_firmware(const Eigen::MatrixXd& m, const GloveCalibration& calibration, bool to_newtons) {
  if (m.cols() != GloveLayout::kForceSensors)
    throw Error(fmt::format("firmware forces: {} columns, expected {}", m.cols(), GloveLayout::kForceSensors));
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (Eigen::Index s = 0; s < m.cols(); ++s) {
    const double k = calibration.sensor_law(static_cast<size_t>(s), Law::Exponential).newtons_per_unit;
    out.col(s) = to_newtons ? Eigen::VectorXd(m.col(s) * k) : Eigen::VectorXd(m.col(s) / k);
  }
  return out;
}
}  // namespace

Eigen::MatrixXd firmware_to_newtons(const Eigen::MatrixXd& firmware, const GloveCalibration& calibration) {
  return scale_firmware(firmware, calibration, true);
}

Eigen::MatrixXd newtons_to_firmware(const Eigen::MatrixXd& newtons, const GloveCalibration& calibration) {
  return scale_firmware(newtons, calibration, false);
}

namespace {

struct Goodness {
  double r_squared, rmse;
};

Goodness goodness(const SensorLaw& law, const Eigen::VectorXd& v, const Eigen::VectorXd& f) {
  const double mean = f.mean();
  double ss_res = 0, ss_tot = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double r = f(i) - law.force(v(i));
    ss_res += r * r;
    ss_tot += (f(i) - mean) * (f(i) - mean);
  }
  return {ss_tot > 0 ? 1.0 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0), std::sqrt(ss_res / v.size())};
}

// Least squares of f ~ k0 + k1 * x.
Eigen::Vector2d line_fit(const Eigen::VectorXd& x, const Eigen::VectorXd& f) {
  Eigen::MatrixXd A(x.size(), 2);
  A.col(0).setOnes();
  A.col(1) = x;
  return A.colPivHouseholderQr().solve(f);
}

// For a fixed exponent p the power law is linear in (pc, pa); returns the SSE and fills them.
double power_sse(double p, const Eigen::VectorXd& v, const Eigen::VectorXd& f, double& pa, double& pc) {
  const Eigen::VectorXd x = v.array().pow(p).matrix();
  const Eigen::Vector2d k = line_fit(x, f);
  pc = k(0);
  pa = k(1);
  return (f - (pc * Eigen::VectorXd::Ones(v.size()) + pa * x)).squaredNorm();
}

}  // namespace

LawFit fit_law(Law law, const Eigen::VectorXd& volts, const Eigen::VectorXd& newtons, double bias, int max_iterations) {
  if (volts.size() != newtons.size())
    throw Error(fmt::format("fit_law: {} voltages but {} forces", volts.size(), newtons.size()));
  for (Eigen::Index i = 0; i < volts.size(); ++i)
    if (!std::isfinite(volts(i)) || !std::isfinite(newtons(i)))
      throw Error(fmt::format("fit_law: row {} is not finite (voltage {}, force {})", i, volts(i), newtons(i)));
  LawFit fit;
  fit.law.law = law;
  switch (law) {
    case Law::Logarithmic: {
      if (volts.size() < 2) throw Error("fit_law: the logarithmic law needs at least 2 points");
      if ((volts.array() <= 0).any()) throw Error("fit_law: the logarithmic law needs positive voltages");
      // F = a ln b + a ln v: a straight line in ln v.
      const Eigen::Vector2d k = line_fit(volts.array().log().matrix(), newtons);
      fit.law.a = k(1);
      if (k(1) == 0) throw Error("fit_law: the forces do not change with the voltage");
      fit.law.b = std::exp(k(0) / k(1));
      break;
    }
    case Law::Exponential: {
      // Only points above the bias carry information about c1 and c2.
      std::vector<Eigen::Index> use;
      for (Eigen::Index i = 0; i < volts.size(); ++i)
        if (volts(i) > bias && newtons(i) > 0) use.push_back(i);
      if (use.size() < 2) throw Error("fit_law: the exponential law needs at least 2 points above the bias with force");
      Eigen::VectorXd x(use.size()), f(use.size());
      for (size_t j = 0; j < use.size(); ++j) {
        x(j) = volts(use[j]) - bias;
        f(j) = newtons(use[j]);
      }
      // ln F = ln c1 + c2 x gives the start; Gauss-Newton then minimises the error in newtons,
      // which the log fit does not.
      const Eigen::Vector2d k = line_fit(x, f.array().log().matrix());
      double c1 = std::exp(k(0)), c2 = k(1);
      double sse = (f.array() - c1 * (c2 * x.array()).exp()).square().sum();
      for (int it = 0; it < max_iterations; ++it) {
        const Eigen::ArrayXd e = (c2 * x.array()).exp();
        const Eigen::VectorXd r = (f.array() - c1 * e).matrix();
        Eigen::MatrixXd J(x.size(), 2);
        J.col(0) = e.matrix();
        J.col(1) = (c1 * x.array() * e).matrix();
        const Eigen::Vector2d step = J.colPivHouseholderQr().solve(r);
        // Halve the step until the error drops (a damped Gauss-Newton step).
        double scale = 1.0, trial_sse = sse;
        double n1 = c1, n2 = c2;
        for (int h = 0; h < 30; ++h, scale *= 0.5) {
          n1 = c1 + scale * step(0);
          n2 = c2 + scale * step(1);
          trial_sse = (f.array() - n1 * (n2 * x.array()).exp()).square().sum();
          if (trial_sse < sse) break;
        }
        fit.iterations = it + 1;
        if (!(trial_sse < sse)) break;
        const double gain = sse - trial_sse;
        c1 = n1;
        c2 = n2;
        sse = trial_sse;
        if (gain <= 1e-14 * std::max(1.0, sse)) break;
      }
      fit.law.bias = bias;
      fit.law.c1 = c1;
      fit.law.c2 = c2;
      break;
    }
    case Law::Power: {
      if (volts.size() < 3) throw Error("fit_law: the power law needs at least 3 points");
      if ((volts.array() <= 0).any()) throw Error("fit_law: the power law needs positive voltages");
      // Variable projection: for each exponent the rest is linear; search the exponent by a
      // grid then golden-section refinement.
      double best_p = 0, best = std::numeric_limits<double>::infinity(), pa = 0, pc = 0;
      for (double p = -4.0; p <= 4.0; p += 0.05) {
        if (std::abs(p) < 1e-9) continue;
        const double sse = power_sse(p, volts, newtons, pa, pc);
        if (sse < best) best = sse, best_p = p;
      }
      double lo = best_p - 0.05, hi = best_p + 0.05;
      const double g = (std::sqrt(5.0) - 1) / 2;
      for (int it = 0; it < max_iterations && hi - lo > 1e-10; ++it) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (power_sse(m1, volts, newtons, pa, pc) < power_sse(m2, volts, newtons, pa, pc)) hi = m2;
        else lo = m1;
        fit.iterations = it + 1;
      }
      fit.law.p = 0.5 * (lo + hi);
      power_sse(fit.law.p, volts, newtons, fit.law.pa, fit.law.pc);
      break;
    }
  }
  const Goodness g = goodness(fit.law, volts, newtons);
  fit.r_squared = g.r_squared;
  fit.rmse = g.rmse;
  return fit;
}

}  // namespace pipeline::glove
