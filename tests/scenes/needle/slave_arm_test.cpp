// The slave arm's closed-form inverse kinematics: round trips over its
// workspace, the nearest solution kept, and unreachable targets refused.
#include <gtest/gtest.h>

#include <random>

#include "scenes/needle/slave_arm.hpp"

namespace falconry::scenes {
namespace {

double pose_error(const ArmPose& a, const ArmPose& b) {
  return (a.position_m - b.position_m).norm() + a.orientation.angularDistance(b.orientation);
}

Joints6 random_joints(const SlaveArmGeometry& g, std::mt19937& rng) {
  Joints6 q{};
  for (std::size_t i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(g.min_rad[i] + 0.05, g.max_rad[i] - 0.05);
    q[i] = u(rng);
  }
  return q;
}

TEST(SlaveArm, InverseKinematicsRoundTripsOverTheWorkspace) {
  const SlaveArmGeometry g;
  std::mt19937 rng(7);
  int solved = 0, tried = 0;
  for (int k = 0; k < 5000; ++k) {
    const Joints6 q = random_joints(g, rng);
    if (std::abs(q[4]) < 0.02) continue;  // the wrist's singularity: rolls not unique
    ++tried;
    const ArmPose target = slave_forward(g, q);
    const auto back = slave_inverse(g, target, q);
    ASSERT_TRUE(back) << "a pose the arm reached must be solvable, k = " << k;
    EXPECT_LT(pose_error(slave_forward(g, *back), target), 1e-9) << k;
    ++solved;
    // from where it is, the arm keeps its own solution
    for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(std::remainder((*back)[i] - q[i], 2 * M_PI), 0.0, 1e-6) << k;
  }
  EXPECT_EQ(solved, tried);
  EXPECT_GT(tried, 4500);
}

TEST(SlaveArm, AtTheWristSingularityThePoseIsStillReached) {
  const SlaveArmGeometry g;
  const Joints6 q{0.3, 1.0, -0.8, 0.4, 0.0, 0.2};
  const ArmPose target = slave_forward(g, q);
  const auto back = slave_inverse(g, target, Joints6{});
  ASSERT_TRUE(back);
  EXPECT_LT(pose_error(slave_forward(g, *back), target), 1e-9);
  EXPECT_NEAR((*back)[3] + (*back)[5], 0.6, 1e-9) << "the two rolls split what they share";
}

TEST(SlaveArm, OutOfReachAndInsideTheShoulderAreRefused) {
  const SlaveArmGeometry g;
  EXPECT_FALSE(slave_inverse(g, ArmPose(Vec3(2.0, 0, 0.3), Eigen::Quaterniond::Identity()), Joints6{}));
  // the wrist centre on the base's axis, nearer than the shoulder offset
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));  // approach along -z
  const double along = g.wrist_to_flange_m + g.tool_m;
  EXPECT_FALSE(slave_inverse(g, ArmPose(Vec3(0.0, 0.0, 0.5 - along), down), Joints6{}));
  // a pose in reach is found again after the refusals (no state)
  const Joints6 q{0.2, 0.8, -1.2, 0.1, 0.9, -0.3};
  EXPECT_TRUE(slave_inverse(g, slave_forward(g, q), q));
}

TEST(SlaveArm, JointLimitsAreKept) {
  SlaveArmGeometry g;
  g.min_rad[4] = 0.1;  // the bend only one way: the flipped wrist is out
  const Joints6 q{0.2, 0.8, -1.2, 0.1, 0.9, -0.3};
  const auto back = slave_inverse(g, slave_forward(g, q), Joints6{});
  ASSERT_TRUE(back);
  EXPECT_GE((*back)[4], 0.1);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_GE((*back)[i], g.min_rad[i]);
    EXPECT_LE((*back)[i], g.max_rad[i]);
  }
  // nothing within every limit: refused
  g.min_rad[2] = 2.0;
  g.max_rad[2] = 2.1;
  EXPECT_FALSE(slave_inverse(g, slave_forward(g, q), q));
}

}  // namespace
}  // namespace falconry::scenes
