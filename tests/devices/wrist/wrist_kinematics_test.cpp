#include "devices/wrist/wrist_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <random>

namespace falconry::devices {
namespace {

Vec3 random_angles(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  return Vec3(u(rng), u(rng), u(rng));
}

Mat3 skew_part(const Mat3& m) { return 0.5 * (m - m.transpose()); }
Vec3 vee(const Mat3& s) { return Vec3(s(2, 1), s(0, 2), s(1, 0)); }

TEST(WristKinematics, RotationIsEquationSixteenWithTheErrata) {
  std::mt19937 rng(1);
  for (int n = 0; n < 100; ++n) {
    const Vec3 q = random_angles(rng);
    const double c4 = std::cos(q[0]), s4 = std::sin(q[0]), c5 = std::cos(q[1]), s5 = std::sin(q[1]),
                 c6 = std::cos(q[2]), s6 = std::sin(q[2]);
    Mat3 eq16;
    eq16 << c4 * c5 * c6 - s4 * s6, -c6 * s4 - c4 * c5 * s6, -c4 * s5,
            c6 * s5, -s5 * s6, c5,  // row 2, column 1 is c6 s5 (errata), not c6 s6
            -c4 * s6 - c5 * c6 * s4, c5 * s4 * s6 - c4 * c6, s4 * s5;
    const Mat3 R = wrist_rotation(q);
    EXPECT_LT((R - eq16).norm(), 1e-14);
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
  // the base rotation of eq. (15) with the corrected row 3, column 3
  Mat3 base;
  base << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_EQ(falcon_R_wrist_base(), base);
}

// omega^ = R_dot R^T: each column of J_SW_omega against central differences of R
TEST(WristKinematics, JacobianMatchesFiniteDifferencesOfTheRotation) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Vec3 q = random_angles(rng);
    const Mat3 J = wrist_jacobian(q);
    const Mat3 R = wrist_rotation(q);
    for (int col = 0; col < 3; ++col) {
      Vec3 dq = Vec3::Zero();
      dq[col] = h;
      const Mat3 Rdot = (wrist_rotation(q + dq) - wrist_rotation(q - dq)) / (2 * h);
      const Vec3 omega = vee(skew_part(Rdot * R.transpose()));
      EXPECT_LT((omega - J.col(col)).norm(), 1e-8) << "column " << col;
    }
  }
}

TEST(WristKinematics, TheHomePoseIsWellAwayFromTheZeroPosesSingularity) {
  const WristParams p;
  auto smallest = [](const Vec3& q) { return Eigen::JacobiSVD<Mat3>(wrist_jacobian(q)).singularValues()(2); };
  EXPECT_LT(smallest(Vec3::Zero()), 1e-9) << "at q = 0 joints 4 and 6 align";
  EXPECT_NEAR(smallest(p.home_rad), std::sqrt(1.0 - std::cos(p.home_rad.y())), 1e-9);
  EXPECT_GT(smallest(p.home_rad), 0.6);
}

TEST(WristKinematics, JointFourFeelsNoTorqueWithoutAYComponent) {
  // seed 001, Fig. 8: the ball's torque (eq. 21) has no y component
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 q = random_angles(rng);
    const Vec3 tau(n(rng), 0.0, n(rng));
    const Vec3 joint = wrist_jacobian(q).transpose() * tau;
    EXPECT_EQ(joint[0], 0.0);
    EXPECT_GT(joint.tail<2>().norm(), 0.0);
  }
}

TEST(WristKinematics, CurrentsFollowTheGearAndSaturateTogether) {
  WristParams p;
  const double Nm_per_A = p.gear_ratio * p.gear_efficiency * p.torque_constant_Nm_A;
  const WristCurrents small = wrist_currents(p, Vec3(0.05, -0.02, 0.0));
  EXPECT_FALSE(small.saturated);
  EXPECT_NEAR(small.current_A[0], 0.05 / Nm_per_A, 1e-12);
  const WristCurrents big = wrist_currents(p, Vec3(1.0, -0.5, 0.25));
  EXPECT_TRUE(big.saturated);
  EXPECT_NEAR(std::abs(big.current_A[0]), p.max_current_A, 1e-12);
  EXPECT_NEAR(big.current_A[1] / big.current_A[0], -0.5, 1e-12) << "direction kept";
  EXPECT_EQ(wrist_currents(p, Vec3(NAN, 0, 0)).current_A, Vec3::Zero());
  EXPECT_NEAR(wrist_angle_rad(p, p.counts_per_motor_rev * p.gear_ratio / 4), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace falconry::devices
