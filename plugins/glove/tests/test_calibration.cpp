#include <gtest/gtest.h>

#include "calibration.h"

#include <pipe/error.h>
#include <pipe/io.h>


#include <test_env.h>

#include <cmath>
#include <random>

using namespace pipeline::glove;

namespace {
GloveCalibration real() { return load_calibration(pipe_test::openbottle_dir() / "glove" / "calibration.yaml"); }
}  // namespace

TEST(GloveCalibration, ReadsTheFirmwareTable) {
  const GloveCalibration cal = real();
  ASSERT_EQ(cal.sensors.size(), 26u);
  EXPECT_EQ(cal.sensors[0].name, "thumb_proximal");
  EXPECT_EQ(cal.sensors[3].firmware.bias, 0.9650);
  EXPECT_EQ(cal.sensors[13].firmware.c1, 38.4854);
  EXPECT_EQ(cal.sensors[13].row, 0);
  EXPECT_EQ(cal.sensors[13].col, 3);
  EXPECT_EQ(cal.sensors[13].link, "palm");
  EXPECT_EQ(cal.logarithmic.b, 44.98);
  EXPECT_EQ(cal.power.p, -0.4798);
}

TEST(GloveCalibration, FirmwareLawAtKnownVoltages) {
  const GloveCalibration cal = real();
  const SensorLaw index_distal = cal.sensors[3].firmware;  // bias 0.965, c1 2.8 g, c2 3.9893
  // The law gives grams-force: 20.58 g, 0.2018 N.
  EXPECT_NEAR(index_distal.force(1.465), 9.80665e-3 * 2.8 * std::exp(3.9893 * 0.5), 1e-12);
  EXPECT_NEAR(index_distal.force(1.465), 0.20181, 1e-5);
  EXPECT_EQ(index_distal.force(0.965), 0.0);  // at the bias: no force
  EXPECT_EQ(index_distal.force(0.2), 0.0);
}

// A glove whose driver really publishes newtons says so in its calibration file; the unit then
// reaches every user of the firmware law (calibrate, the driver-layout streams, the simulator).
TEST(GloveCalibration, TheFileNamesTheFirmwareLawsUnit) {
  const std::string body = pipeline::io::read_file(pipe_test::openbottle_dir() / "glove" / "calibration.yaml");
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "firmware_unit";
  std::filesystem::create_directories(dir);
  const auto with_unit = [&](const std::string& line) {
    const std::filesystem::path f = dir / "calibration.yaml";
    pipeline::io::write_file_atomic(f, line + body);
    return f;
  };
  const double v = 1.465, grams = real().sensors[3].firmware.force(v) / 9.80665e-3;
  EXPECT_NEAR(load_calibration(with_unit("firmware_unit: gram-force\n")).sensors[3].firmware.force(v),
              9.80665e-3 * grams, 1e-12);
  const GloveCalibration newtons = load_calibration(with_unit("firmware_unit: newton\n"));
  EXPECT_NEAR(newtons.sensors[3].firmware.force(v), grams, 1e-9);
  EXPECT_NEAR(newtons.sensors[3].firmware.voltage(grams), v, 1e-9);
  EXPECT_EQ(newtons.logarithmic.newtons_per_unit, 9.80665);  // the thesis' laws keep their kilograms
  try {
    load_calibration(with_unit("firmware_unit: pound\n"));
    FAIL() << "an unknown unit was accepted";
  } catch (const pipeline::Error& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.yaml:1: field 'firmware_unit' is 'pound'"), std::string::npos)
        << e.what();
  }
}

TEST(GloveCalibration, ThesisLawsAtKnownVoltages) {
  const GloveCalibration cal = real();
  // Logarithmic: W = 0.569 ln(44.98 V) kg; at V = 1 V, 0.569 * 3.8062 = 2.1657 kg = 21.238 N.
  EXPECT_NEAR(cal.logarithmic.force(1.0), 9.80665 * 0.569 * std::log(44.98), 1e-12);
  EXPECT_NEAR(cal.logarithmic.force(1.0), 21.238, 1e-3);
  EXPECT_EQ(cal.logarithmic.force(0.01), 0.0);  // below 1/b the law would go negative
  // Power: W = -1.067 V^-0.4798 + 3.244; at V = 1 V, 2.177 kg.
  EXPECT_NEAR(cal.power.force(1.0), 9.80665 * 2.177, 1e-12);
}

TEST(GloveCalibration, InversesReadBack) {
  const GloveCalibration cal = real();
  for (double f : {3.0, 7.5, 25.0}) {  // newtons
    const SensorLaw s = cal.sensors[5].firmware;
    EXPECT_NEAR(s.force(s.voltage(f)), f, 1e-9);
    EXPECT_NEAR(cal.logarithmic.force(cal.logarithmic.voltage(f)), f, 1e-9);
  }
  EXPECT_NEAR(cal.power.force(cal.power.voltage(20.0)), 20.0, 1e-9);
  EXPECT_THROW(cal.power.voltage(40.0), pipeline::Error);  // the power law saturates at 3.244 kg
  // Dead band of the exponential law between 0 and c1 (17.03 g, 0.167 N): a palm push of newtons
  // is far above it.
  const SensorLaw palm = cal.sensors[10].firmware;
  const double c1 = palm.c1 * palm.newtons_per_unit;
  EXPECT_EQ(palm.force(palm.voltage(0.3 * c1)), 0.0);
  EXPECT_NEAR(palm.force(palm.voltage(0.9 * c1)), c1, 1e-9);
  EXPECT_NEAR(palm.force(palm.voltage(12.0)), 12.0, 1e-9);
}

TEST(GloveCalibration, CalibrateAppliesEachSensorAndTheWiringQuirk) {
  const GloveCalibration cal = real();
  Eigen::MatrixXd v = Eigen::MatrixXd::Constant(2, 26, 1.6);
  v(1, 24) = 0.0;
  const Eigen::MatrixXd f = calibrate(v, cal, Law::Exponential, false);
  EXPECT_NEAR(f(0, 4), 9.80665e-3 * 2.857 * std::exp(4.9741 * (1.6 - 1.51)), 1e-12);
  EXPECT_EQ(f(1, 24), 0.0);
  const Eigen::MatrixXd q = calibrate(v, cal, Law::Exponential, true);
  EXPECT_EQ(q(1, 24), q(1, 20));
  EXPECT_EQ(q(1, 25), q(1, 21));
  EXPECT_THROW(calibrate(Eigen::MatrixXd::Zero(2, 25), cal, Law::Exponential, false), pipeline::Error);
}

TEST(GloveCalibration, RefitsRecoverTheThesisLawsWithTheirR2) {
  // The thesis weights: 0.1..1.0 kg by 0.1, then 1.2, 1.5 and 2.0 kg.
  std::vector<double> kg;
  for (int i = 1; i <= 10; ++i) kg.push_back(0.1 * i);
  for (double w : {1.2, 1.5, 2.0}) kg.push_back(w);
  const GloveCalibration cal = real();
  Eigen::VectorXd f(kg.size()), v(kg.size());
  for (size_t i = 0; i < kg.size(); ++i) {
    f(i) = kg[i] * 9.80665;
    v(i) = cal.logarithmic.voltage(0.25 * f(i));  // a sensor that reads a quarter of the load
  }
  const Eigen::VectorXd quarter = 0.25 * f;
  const LawFit log_fit = fit_law(Law::Logarithmic, v, quarter);
  EXPECT_NEAR(log_fit.law.a, 0.569 * 9.80665, 1e-9);  // fitted in newtons
  EXPECT_NEAR(log_fit.law.b, 44.98, 1e-6);
  EXPECT_NEAR(log_fit.r_squared, 1.0, 1e-12);

  // Exponential data with a known law and noise: coefficients back within noise, R^2 < 1.
  SensorLaw truth;
  truth.law = Law::Exponential;
  truth.bias = 1.0;
  truth.c1 = 2.6;
  truth.c2 = 3.7;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::VectorXd ve(13), fe(13);
  for (int i = 0; i < 13; ++i) {
    ve(i) = 1.05 + 0.05 * i;
    fe(i) = truth.force(ve(i)) * (1 + noise(rng));
  }
  const LawFit exp_fit = fit_law(Law::Exponential, ve, fe, 1.0);
  EXPECT_NEAR(exp_fit.law.c1, 2.6, 0.2);
  EXPECT_NEAR(exp_fit.law.c2, 3.7, 0.2);
  EXPECT_GT(exp_fit.r_squared, 0.98);
  EXPECT_LT(exp_fit.r_squared, 1.0);
  EXPECT_GT(exp_fit.iterations, 0);

  // The power law refit on its own curve.
  Eigen::VectorXd vp(13), fp(13);
  for (int i = 0; i < 13; ++i) {
    vp(i) = 0.2 + 0.3 * i;
    fp(i) = cal.power.force(vp(i));
  }
  const LawFit pow_fit = fit_law(Law::Power, vp, fp / 9.80665);  // in kilograms, as the thesis
  EXPECT_NEAR(pow_fit.law.p, -0.4798, 1e-5);
  EXPECT_NEAR(pow_fit.law.pa, -1.067, 1e-4);
  EXPECT_NEAR(pow_fit.law.pc, 3.244, 1e-4);
  EXPECT_GT(pow_fit.r_squared, 0.999999);

  // A logarithmic law fitted to power-law data is worse than the power law itself.
  EXPECT_LT(fit_law(Law::Logarithmic, vp, fp / 9.80665).r_squared, pow_fit.r_squared);
}

TEST(GloveCalibration, FitRejectsBadData) {
  Eigen::VectorXd v(3), f(3);
  v << 1, 2, std::nan("");
  f << 1, 2, 3;
  EXPECT_THROW(fit_law(Law::Logarithmic, v, f), pipeline::Error);
  EXPECT_THROW(fit_law(Law::Logarithmic, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)), pipeline::Error);
  EXPECT_THROW(fit_law(Law::Power, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(3)), pipeline::Error);
}
