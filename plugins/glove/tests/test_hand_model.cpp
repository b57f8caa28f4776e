#include <gtest/gtest.h>

#include "hand_model.h"

#include <pipe/error.h>

#include <test_env.h>

#include <cmath>
#include <fstream>
#include <random>

using namespace pipeline::glove;
using pipeline::GloveLayout;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

HandModel model() { return load_hand_model(pipe_test::openbottle_dir() / "glove" / "hand.yaml"); }

// Joint vector with the index finger's (beta, theta1, theta2, theta3) set.
Eigen::VectorXd index_joints(double beta, double t1, double t2, double t3) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(19);
  q.segment<4>(3) << beta, t1, t2, t3;
  return q;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

}  // namespace

TEST(GloveHandModel, DhTransformIsCraigsConvention) {
  // RotX(alpha) TransX(a) RotZ(theta) TransZ(d), the matrix of thesis eq. 2.1.
  const DhRow row{0.3, 0.02, 0.1, 0.01};
  const double q = 0.4, th = 0.5, ca = std::cos(0.3), sa = std::sin(0.3);
  Eigen::Matrix4d expected;
  expected << std::cos(th), -std::sin(th), 0, 0.02,                    //
      std::sin(th) * ca, std::cos(th) * ca, -sa, -sa * 0.01,            //
      std::sin(th) * sa, std::cos(th) * sa, ca, ca * 0.01,              //
      0, 0, 0, 1;
  EXPECT_LT((dh_transform(row, q).matrix() - expected).norm(), 1e-12);
}

TEST(GloveHandModel, FlatHandPoses) {
  const HandModel m = model();
  const HandPose p = forward_kinematics(m, Eigen::VectorXd::Zero(19));
  // Index MCP at (palm length / 2, -3/8 palm width); fingertip 3 + 2.5 + 2.5 cm further along x.
  expect_near(p.fingertips[1], {0.045 + 0.08, -0.03375, 0});
  expect_near(p.fingertips[2], {0.045 + 0.08, -0.01125, 0});
  expect_near(p.fingertips[4], {0.045 + 0.08, 0.03375, 0});
  // Thumb: CMC at (-2.25 cm, -4.5 cm), 6 cm along the 45-degree heading.
  expect_near(p.fingertips[0], {-0.0225 + 0.06 * std::cos(kPi / 4), -0.045 - 0.06 * std::sin(kPi / 4), 0});
  for (int s = 0; s < 26; ++s) expect_near(p.sensor_normal.row(s).transpose(), {0, 0, 1});
  // index_proximal sensor at the middle of the proximal phalanx; palm_0_0 cell centre.
  expect_near(p.sensor_position.row(2).transpose(), {0.045 + 0.015, -0.03375, 0});
  expect_near(p.sensor_position.row(10).transpose(), {0.03, -0.03, 0.015});
  for (const auto& link : p.links) EXPECT_LT((link.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(GloveHandModel, FlexedIndexAgainstHandComputedPoses) {
  const HandModel m = model();
  // MCP flexed 90 degrees: the finger points out of the palm (+z).
  HandPose p = forward_kinematics(m, index_joints(0, 90 * kDeg, 0, 0));
  expect_near(p.fingertips[1], {0.045, -0.03375, 0.08});
  expect_near(p.sensor_normal.row(2).transpose(), {-1, 0, 0});  // its palmar side faces the wrist
  expect_near(p.sensor_position.row(3).transpose(), {0.045, -0.03375, 0.0675});
  // MCP and PIP at 90: the middle and distal phalanges point back towards the wrist.
  p = forward_kinematics(m, index_joints(0, 90 * kDeg, 90 * kDeg, 0));
  expect_near(p.fingertips[1], {0.045 - 0.05, -0.03375, 0.03});
  expect_near(p.links[4].translation(), {0.045, -0.03375, 0.03});  // index_middle starts at the PIP
  // Abduction of 15 degrees only.
  p = forward_kinematics(m, index_joints(15 * kDeg, 0, 0, 0));
  expect_near(p.fingertips[1], {0.045 + 0.08 * std::cos(15 * kDeg), -0.03375 + 0.08 * std::sin(15 * kDeg), 0});
}

TEST(GloveHandModel, ClampsToTheJointLimits) {
  const HandModel m = model();
  const Eigen::VectorXd q = clamp_joints(m, index_joints(30 * kDeg, -10 * kDeg, 130 * kDeg, 45 * kDeg));
  EXPECT_NEAR(q(3), 15 * kDeg, 1e-12);
  EXPECT_NEAR(q(4), 0, 1e-12);
  EXPECT_NEAR(q(5), 110 * kDeg, 1e-12);
  EXPECT_NEAR(q(6), 45 * kDeg, 1e-12);
}

TEST(GloveHandModel, JointAnglesFromImusRecoverTheConfigurationWhateverTheMounts) {
  const HandModel m = model();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  auto random_rotation = [&] {
    return Eigen::Quaterniond(Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized()));
  };
  std::array<Eigen::Quaterniond, GloveLayout::kImus> mounts;
  mounts[0] = Eigen::Quaterniond::Identity();
  for (int i = 1; i < GloveLayout::kImus; ++i) mounts[static_cast<size_t>(i)] = random_rotation();
  const Eigen::Quaterniond palm_cal = random_rotation(), palm_now = random_rotation();
  const Eigen::VectorXd calibration = imu_quaternions(m, Eigen::VectorXd::Zero(19), palm_cal, mounts);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(19);
    int k = 0;
    for (const Chain& c : m.chains)
      for (const JointLimits& l : c.limits) q(k++) = l.min + u(rng) * (l.max - l.min);
    const Eigen::VectorXd imus = imu_quaternions(m, q, palm_now, mounts);
    const Eigen::VectorXd back = joint_angles(m, relative_orientations(imus, calibration));
    EXPECT_LT((back - q).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(GloveHandModel, BadFilesAreErrors) {
  pipe_test::TempDir dir;
  {
    std::ofstream(dir / "hand.yaml") << "palm: {width: 0.09, length: -1, height: 0.03, force_grid_size: 0.08}\n";
  }
  try {
    load_hand_model(dir / "hand.yaml");
    FAIL();
  } catch (const pipeline::Error& e) {
    EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_hand_model(dir / "missing.yaml"), pipeline::Error);
}

// Near full flexion the proximal phalanx points along the palm's normal, and its direction no
// longer tells the abduction: with 0.2 degrees of IMU noise it read 7.9 degrees off. The flexion
// axis does not move with the flexion, so abduction read from it stays within a degree.
TEST(GloveHandModel, AbductionStaysStableAtFullFlexion) {
  const HandModel m = model();
  std::array<Eigen::Quaterniond, GloveLayout::kImus> mounts;
  for (auto& q : mounts) q = Eigen::Quaterniond::Identity();
  const Eigen::VectorXd calibration = imu_quaternions(m, Eigen::VectorXd::Zero(19), Eigen::Quaterniond::Identity(), mounts);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> axis(0, 1);
  double worst = 0;
  for (double flexion : {88.0, 89.0, 90.0})
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = index_joints(10 * kDeg, flexion * kDeg, 20 * kDeg, 10 * kDeg);
      Eigen::VectorXd imus = imu_quaternions(m, q, Eigen::Quaterniond::Identity(), mounts);
      // 0.2 degrees of orientation noise on the index's proximal IMU (link 3, w x y z).
      const Eigen::Quaterniond noise(Eigen::AngleAxisd(0.2 * kDeg, Eigen::Vector3d(axis(rng), axis(rng), axis(rng)).normalized()));
      const Eigen::Quaterniond imu(imus(12), imus(13), imus(14), imus(15));
      const Eigen::Quaterniond noisy = noise * imu;
      imus.segment<4>(12) << noisy.w(), noisy.x(), noisy.y(), noisy.z();
      const Eigen::VectorXd back = joint_angles(m, relative_orientations(imus, calibration));
      worst = std::max(worst, std::abs(back(3) - q(3)));
      EXPECT_NEAR(back(4), q(4), 0.5 * kDeg) << "flexion " << flexion;
    }
  EXPECT_LT(worst, 1.0 * kDeg) << "worst abduction error " << worst / kDeg << " degrees";
}
