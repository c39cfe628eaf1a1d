#include "devices/composite/dual_falcon.hpp"

#include <gtest/gtest.h>

#include <random>

#include "devices/falcon/falcon_model.hpp"

namespace falconry::devices {
namespace {

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

TEST(DualFalcon, SeedGeometryReproducesThePaper) {
  const DualFalconGeometry g = seed_dual_falcon_geometry();
  const StylusPose home = stylus_pose(g, Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(home.link_length_m, 0.1652, 1e-12);
  EXPECT_NEAR(home.length_drift_m, 0.0, 1e-12);
  EXPECT_LT(home.handle_m.norm(), 1e-12) << "the stylus middle is the origin at home";
  // Falcon 2 is Falcon 1 rotated 90 degrees about z
  const Mat3 relative = g.falcons[0].device_R_falcon.transpose() * g.falcons[1].device_R_falcon;
  EXPECT_TRUE(relative.isApprox(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix()));
  // each Falcon's base (mechanism origin) is 401.9 mm from the stylus middle
  const FalconModel model;
  for (const FalconMount& m : g.falcons) {
    const Vec3 base = m.device_R_falcon * mechanism_to_device(model, Vec3::Zero()) + m.centre_m;
    EXPECT_NEAR((base - home.handle_m).norm(), 0.4019, 1e-9);
  }
  EXPECT_TRUE(home.orientation.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(DualFalcon, PoseFollowsTheJoints) {
  const DualFalconGeometry g = seed_dual_falcon_geometry();
  // Falcon 1 moves its grip toward the user by 1 cm: joint A moves +x, the stylus tilts about y
  const StylusPose pose = stylus_pose(g, Vec3(0.01, 0, 0), Vec3::Zero());
  EXPECT_TRUE(pose.joint_a_m.isApprox(Vec3(0.01, 0, 0.0826)));
  EXPECT_TRUE(pose.handle_m.isApprox(Vec3(0.005, 0, 0)));
  EXPECT_GT(pose.axis.x(), 0.0);
  EXPECT_NEAR(pose.axis.norm(), 1.0, 1e-15);
  EXPECT_GT(pose.length_drift_m, 0.0);
  // the quaternion turns the home axis onto the axis, with no roll: its
  // rotation axis is perpendicular to both
  EXPECT_TRUE((pose.orientation * home_axis(g)).isApprox(pose.axis));
  const Eigen::AngleAxisd aa(pose.orientation);
  EXPECT_NEAR(aa.axis().dot(pose.axis), 0.0, 1e-12);
  EXPECT_NEAR(aa.angle(), std::atan2(0.01, 0.1652), 1e-12);
}

TEST(DualFalcon, GripsForAPoseAreTheInverseOfThePose) {
  std::mt19937 rng(3);
  for (double lambda : {0.5, 0.3}) {
    DualFalconGeometry g = seed_dual_falcon_geometry();
    g.handle_ratio = lambda;
    for (int n = 0; n < 200; ++n) {
      const Vec3 handle = random_vec(rng, 0.02);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, random_vec(rng, 1.0).normalized()));
      const std::array<Vec3, 2> grips = grips_for_pose(g, handle, q);
      const StylusPose pose = stylus_pose(g, grips[0], grips[1]);
      EXPECT_LT((pose.handle_m - handle).norm(), 1e-12);
      EXPECT_LT((pose.axis - q * home_axis(g)).norm(), 1e-12);
      EXPECT_NEAR(pose.length_drift_m, 0.0, 1e-12) << "a rigid stylus";
    }
  }
}

TEST(DualFalcon, GripForcesAddUpToTheWrenchTheyWereDistributedFrom) {
  std::mt19937 rng(8);
  const DualFalconGeometry g = seed_dual_falcon_geometry();
  for (int n = 0; n < 200; ++n) {
    const StylusPose pose = stylus_pose(g, random_vec(rng, 0.03), random_vec(rng, 0.03));
    const Vec3 F = random_vec(rng, 5.0), tau = random_vec(rng, 0.5);
    const StylusWrench w = distribute_wrench(g, pose, F, tau);
    const Wrench back = grip_forces_at_handle(g, pose, w.falcon_forces_N);
    EXPECT_LT((back.force_N - F).norm(), 1e-12);
    EXPECT_LT((back.torque_Nm - (tau - w.unrendered_roll_Nm * pose.axis)).norm(), 1e-12)
        << "the torque less its roll about the stylus, which no grip force makes";
  }
}

TEST(DualFalcon, DistributionBalancesForceAndPerpendicularTorqueWithMinimumNorm) {
  std::mt19937 rng(42);
  for (double lambda : {0.5, 0.3, 0.8}) {
    DualFalconGeometry g = seed_dual_falcon_geometry();
    g.handle_ratio = lambda;
    for (int n = 0; n < 500; ++n) {
      const StylusPose pose = stylus_pose(g, random_vec(rng, 0.03), random_vec(rng, 0.03));
      const Vec3 F = random_vec(rng, 5.0), tau = random_vec(rng, 0.5);
      const StylusWrench w = distribute_wrench(g, pose, F, tau);
      const Vec3& u = pose.axis;
      const Vec3 ra = pose.joint_a_m - pose.handle_m, rb = pose.joint_b_m - pose.handle_m;
      EXPECT_LT((w.joint_forces_N[0] + w.joint_forces_N[1] - F).norm(), 1e-12);
      const Vec3 tau_perp = tau - tau.dot(u) * u;
      EXPECT_LT((ra.cross(w.joint_forces_N[0]) + rb.cross(w.joint_forces_N[1]) - tau_perp).norm(), 1e-12);
      EXPECT_NEAR(w.unrendered_roll_Nm, tau.dot(u), 1e-15);
      // the only freedom is a squeeze s u added to A and taken from B: the norm is least at s = 0
      const double base = w.joint_forces_N[0].squaredNorm() + w.joint_forces_N[1].squaredNorm();
      for (double s : {-1e-3, 1e-3}) {
        const double other = (w.joint_forces_N[0] + s * u).squaredNorm() + (w.joint_forces_N[1] - s * u).squaredNorm();
        EXPECT_GT(other, base);
      }
      // each Falcon's force is its joint force in its own axes
      for (int i = 0; i < 2; ++i) {
        EXPECT_LT((g.falcons[i].device_R_falcon * w.falcon_forces_N[i] - w.joint_forces_N[i]).norm(), 1e-12);
      }
    }
  }
}

TEST(DualFalcon, SaturationScalesBothFalconsTogether) {
  const FalconModel model;
  FalconIk ik;
  ASSERT_EQ(inverse_kinematics(model, model.workspace_centre_m(), ik), IkStatus::ok);
  Mat3 J;
  ASSERT_TRUE(forward_jacobian(ik, J));
  // Falcon 1 asked for far more than it can give, Falcon 2 for little
  const std::array<Vec3, 2> forces = {Vec3(40.0, 0, 0), Vec3(0.5, 0.2, 0)};
  const DualMotorCommands c = dual_motor_commands({J, J}, forces);
  EXPECT_LT(c.scale, 1.0);
  EXPECT_TRUE(c.falcons[0].saturated && c.falcons[1].saturated);
  int peak = 0;
  for (int i = 0; i < 3; ++i) peak = std::max(peak, std::abs(int(c.falcons[0].counts[i])));
  EXPECT_EQ(peak, kMaxMotorCommand);
  // Falcon 2 was scaled by the same factor although it was far from its limit
  const Vec3 tau2 = joint_torques_Nm(J, device_vector_to_mechanism(forces[1]));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.falcons[1].counts[i], std::round(kCountsPerNm * tau2[i] * c.scale), 0.5);
  // no saturation: scale 1 and the plain commands
  const DualMotorCommands small = dual_motor_commands({J, J}, {Vec3(1, 0, 0), Vec3(0, 1, 0)});
  EXPECT_EQ(small.scale, 1.0);
  EXPECT_FALSE(small.falcons[0].saturated);
}

}  // namespace
}  // namespace falconry::devices
