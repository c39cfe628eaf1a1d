#include "engine/teleoperation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "devices/rotation_between.hpp"

namespace falconry::engine {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;

constexpr double kDt = 1e-3;

TEST(Admittance, StaticOffsetIsForceOverStiffness) {
  AdmittanceController a;
  a.reset(Vec3::Zero(), Quaterniond::Identity());
  const Vec3 F(3.2, -1.6, 0.8);
  const Vec3 tau(0.05, 0.0, -0.1);
  for (int k = 0; k < 20000; ++k) a.step(Vec3(0.01, 0, 0), Quaterniond::Identity(), F, tau, kDt);
  EXPECT_LT((a.position_m() - (Vec3(0.01, 0, 0) + F / 160.0)).norm(), 1e-9);
  EXPECT_LT((rotation_log(a.orientation()) - tau / 5.0).norm(), 1e-9);
  EXPECT_LT(a.velocity_m_s().norm(), 1e-9);
}

TEST(Admittance, StepResponseSettlesWithoutOvershoot) {
  AdmittanceController a;
  a.reset(Vec3::Zero(), Quaterniond::Identity());
  // the master jumps 2 cm: x_c follows, overdamped (ratio 1.19)
  double peak = 0.0;
  int settled_at = -1;
  for (int k = 0; k < 5000; ++k) {
    a.step(Vec3(0.02, 0, 0), Quaterniond(AngleAxisd(0.3, Vec3::UnitZ())), Vec3::Zero(), Vec3::Zero(), kDt);
    peak = std::max(peak, a.position_m().x());
    if (settled_at < 0 && std::abs(a.position_m().x() - 0.02) < 0.0002) settled_at = k;
  }
  EXPECT_LE(peak, 0.02 + 1e-12) << "no overshoot";
  EXPECT_GT(settled_at, 100);
  EXPECT_LT(settled_at, 2000) << "within 2 s";
  EXPECT_NEAR(AngleAxisd(a.orientation()).angle(), 0.3, 1e-6);
}

TEST(Admittance, NoGrowthOverSixtySecondsAtTableOneGains) {
  AdmittanceController a;
  a.reset(Vec3::Zero(), Quaterniond::Identity());
  double late_max = 0.0;
  for (int k = 0; k < 60000; ++k) {
    // an impulsive start, then nothing: the state must only decay
    const Vec3 F = k < 10 ? Vec3(50, -30, 20) : Vec3::Zero();
    const Vec3 tau = k < 10 ? Vec3(1, 2, -1) : Vec3::Zero();
    a.step(Vec3::Zero(), Quaterniond::Identity(), F, tau, kDt);
    if (k > 50000) late_max = std::max(late_max, a.position_m().norm() + rotation_log(a.orientation()).norm());
  }
  EXPECT_LT(late_max, 1e-12);
}

TEST(Coupling, ForceOpposesTheErrorAndTheSlaveGetsTheOpposite) {
  const CouplingGains g = coupling_preset_coupled();
  const Quaterniond qm(AngleAxisd(0.1, Vec3::UnitY()));
  const CouplingWrench c = coupling(g, Vec3(0.02, 0, 0), Vec3(0.1, 0, 0), Vec3(0.01, 0, 0), Vec3::Zero(), qm,
                                    Vec3::Zero(), Quaterniond::Identity(), Vec3::Zero());
  // 170 N/m x 1 cm + 5 N s/m x 0.1 m/s, pulling the master back toward the slave
  EXPECT_TRUE(c.master_force_N.isApprox(Vec3(-(170.0 * 0.01 + 5.0 * 0.1), 0, 0)));
  EXPECT_TRUE(c.master_torque_Nm.isApprox(Vec3(0, -4.0 * 0.1, 0)));
  EXPECT_EQ(c.slave_force_N, -c.master_force_N);
  EXPECT_EQ(c.slave_torque_Nm, -c.master_torque_Nm);
  const CouplingWrench none = coupling(coupling_preset_uncoupled(), Vec3(0.02, 0, 0), Vec3::Zero(), Vec3::Zero(),
                                       Vec3::Zero(), qm, Vec3::Zero(), Quaterniond::Identity(), Vec3::Zero());
  EXPECT_EQ(none.master_force_N, Vec3::Zero());
}

TEST(Rotation, LogAndExpAreInverse) {
  for (const Vec3& v : {Vec3(0.1, -0.2, 0.3), Vec3(1e-14, 0, 0), Vec3(0, 3.0, 0)}) {
    EXPECT_LT((rotation_log(rotation_exp(v)) - v).norm(), 1e-12);
  }
  // the shorter way round
  EXPECT_NEAR(rotation_log(Quaterniond(AngleAxisd(1.5 * M_PI, Vec3::UnitX()))).x(), -0.5 * M_PI, 1e-12);
}

TEST(Rotation, RotationBetweenTurnsOneDirectionOntoAnotherTheShortestWay) {
  std::srand(7);
  for (int i = 0; i < 500; ++i) {
    const Vec3 a = Vec3::Random().normalized() * (0.5 + i % 3), b = Vec3::Random().normalized();
    const Eigen::Quaterniond q = rotation_between(a, b);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((q * a.normalized() - b).norm(), 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(q).angle(), std::acos(std::clamp(a.normalized().dot(b), -1.0, 1.0)), 1e-9)
        << "no more turn than the angle between them";
  }
  for (const Vec3& a : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0.3, -0.4, 0.5).normalized()}) {
    const Eigen::Quaterniond q = rotation_between(a, Vec3(-a));
    EXPECT_LT((q * a + a).norm(), 1e-12) << "opposite directions: half a turn";
    EXPECT_LT((rotation_between(a, a).coeffs() - Eigen::Quaterniond::Identity().coeffs()).norm(), 1e-12);
  }
  const Eigen::Quaternionf f = rotation_between<float>(Eigen::Vector3f::UnitZ(), Eigen::Vector3f(0, 1, 0));
  EXPECT_LT((f * Eigen::Vector3f::UnitZ() - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f);
}

}  // namespace
}  // namespace falconry::engine
