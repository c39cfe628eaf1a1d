#include "engine/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace falconry::engine {
namespace {

using std::chrono::milliseconds;

TEST(ForceGuard, NothingBeforeStart) {
  ForceGuard g;
  EXPECT_EQ(g.filter(Vec3(1, 0, 0), milliseconds(100)), Vec3::Zero());
}

TEST(ForceGuard, RampsInLinearly) {
  ForceGuard g(ForceLimits{8.9, 1.0, milliseconds(500)});
  g.start(milliseconds(0));
  EXPECT_EQ(g.filter(Vec3(2, 0, 0), milliseconds(0)), Vec3::Zero());
  EXPECT_TRUE(g.filter(Vec3(2, 0, 0), milliseconds(250)).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(g.filter(Vec3(2, 0, 0), milliseconds(900)).isApprox(Vec3(2, 0, 0)));
}

TEST(ForceGuard, AShorterRampSetMidRampStartsAgainFromZero) {
  ForceGuard g(ForceLimits{8.9, 1.0, milliseconds(10000)});
  g.start(milliseconds(0));
  EXPECT_NEAR(g.ramp_factor(milliseconds(1000)), 0.1, 1e-12);
  // 0.5 s from the start would already be past: it must not jump to full force
  g.set_limits(ForceLimits{8.9, 1.0, milliseconds(500)}, milliseconds(1000));
  EXPECT_EQ(g.ramp_factor(milliseconds(1000)), 0.0);
  EXPECT_NEAR(g.ramp_factor(milliseconds(1250)), 0.5, 1e-12);
  // a longer one keeps its start
  g.set_limits(ForceLimits{8.9, 1.0, milliseconds(1000)}, milliseconds(1250));
  EXPECT_NEAR(g.ramp_factor(milliseconds(1250)), 0.25, 1e-12);
}

TEST(ForceGuard, LimitsTheMagnitudeAndKeepsTheDirection) {
  ForceGuard g(ForceLimits{5.0, 1.0, Nanos{0}});
  g.start(Nanos{0});
  const Vec3 f = g.filter(Vec3(6, 8, 0), milliseconds(1));
  EXPECT_NEAR(f.norm(), 5.0, 1e-12);
  EXPECT_TRUE(f.normalized().isApprox(Vec3(0.6, 0.8, 0)));
  EXPECT_EQ(g.limited_count(), 1u);
}

TEST(ForceGuard, NonFiniteForceIsZeroInTheSameTickAndLatches) {
  ForceGuard g(ForceLimits{8.9, 1.0, Nanos{0}});
  g.start(Nanos{0});
  EXPECT_EQ(g.filter(Vec3(std::nan(""), 1, 1), milliseconds(1)), Vec3::Zero());
  EXPECT_TRUE(g.fault_latched());
  EXPECT_EQ(g.filter(Vec3(1, 1, 1), milliseconds(2)), Vec3::Zero()) << "latched";
  EXPECT_EQ(g.filter(Vec3(INFINITY, 0, 0), milliseconds(3)), Vec3::Zero());
  EXPECT_EQ(g.non_finite_count(), 2u);
  // clearing ramps in again from zero
  ForceGuard r(ForceLimits{8.9, 1.0, milliseconds(100)});
  r.start(Nanos{0});
  (void)r.filter(Vec3(NAN, 0, 0), milliseconds(200));
  r.clear_fault(milliseconds(300));
  EXPECT_TRUE(r.filter(Vec3(4, 0, 0), milliseconds(350)).isApprox(Vec3(2, 0, 0)));
}

}  // namespace
}  // namespace falconry::engine

namespace falconry::engine {
namespace {

TEST(ForceGuardWrench, LimitsForceAndTorqueSeparately) {
  ForceGuard g(ForceLimits{5.0, 0.2, Nanos{0}});
  g.start(Nanos{0});
  const Nanos T = std::chrono::milliseconds(1);
  const Wrench w = g.filter(Wrench{Vec3(0, 6, 8), Vec3(0.3, 0, 0.4)}, T, T, T);
  EXPECT_NEAR(w.force_N.norm(), 5.0, 1e-12);
  EXPECT_NEAR(w.torque_Nm.norm(), 0.2, 1e-12);
  EXPECT_TRUE(w.torque_Nm.normalized().isApprox(Vec3(0.6, 0, 0.8)));
  const Wrench nan = g.filter(Wrench{Vec3::Zero(), Vec3(NAN, 0, 0)}, 2 * T, T, T);
  EXPECT_EQ(nan.force_N, Vec3::Zero());
  EXPECT_EQ(nan.torque_Nm, Vec3::Zero());
  EXPECT_TRUE(g.fault_latched());
}

TEST(ForceGuardWrench, AStalledLoopZeroesAndRampsInAgain) {
  ForceGuard g(ForceLimits{8.9, 1.0, std::chrono::milliseconds(100)});
  const Nanos T = std::chrono::milliseconds(1);
  g.start(Nanos{0});
  const Wrench full = g.filter(Wrench{Vec3(2, 0, 0), Vec3::Zero()}, std::chrono::milliseconds(500), T, T);
  EXPECT_NEAR(full.force_N.x(), 2.0, 1e-12);
  // the next tick comes 6 ms late: a stall
  const Wrench after = g.filter(Wrench{Vec3(2, 0, 0), Vec3::Zero()}, std::chrono::milliseconds(506), 6 * T, T);
  EXPECT_EQ(after.force_N, Vec3::Zero());
  EXPECT_EQ(g.stall_count(), 1u);
  const Wrench ramping = g.filter(Wrench{Vec3(2, 0, 0), Vec3::Zero()}, std::chrono::milliseconds(556), T, T);
  EXPECT_NEAR(ramping.force_N.x(), 1.0, 1e-9);
  // a late tick under the limit is not a stall
  (void)g.filter(Wrench{}, std::chrono::milliseconds(560), 4 * T, T);
  EXPECT_EQ(g.stall_count(), 1u);
}

TEST(ForceGuardWrench, AStallIsFiveMillisecondsAtEveryRate) {
  // at 4 kHz a tick 4 ms late (16 periods) is a loaded machine's lateness,
  // not a stall: counted in periods, it restarted the ramp 45 times in 10 s
  for (const double rate : {500.0, 1000.0, 4000.0}) {
    SCOPED_TRACE(rate);
    ForceGuard g;
    const Nanos T = from_seconds(1.0 / rate);
    g.start(Nanos{0});
    (void)g.filter(Wrench{Vec3(1, 0, 0), Vec3::Zero()}, std::chrono::seconds(1), T, T);
    (void)g.filter(Wrench{Vec3(1, 0, 0), Vec3::Zero()}, std::chrono::seconds(2), std::chrono::microseconds(4900), T);
    EXPECT_EQ(g.stall_count(), 0u);
    (void)g.filter(Wrench{Vec3(1, 0, 0), Vec3::Zero()}, std::chrono::seconds(3), std::chrono::microseconds(5100), T);
    EXPECT_EQ(g.stall_count(), 1u);
  }
}

TEST(Passivity, ColgateAndBrownCondition) {
  // b > K T / 2 + |B|
  const PassivityCheck ok = passivity(2000.0, 0.5, 1e-3, 4.0);
  EXPECT_NEAR(ok.required_damping_N_s_m, 1.5, 1e-12);
  EXPECT_TRUE(ok.passive());
  EXPECT_NEAR(ok.max_stiffness_N_m, 7000.0, 1e-9);
  EXPECT_FALSE(passivity(8000.0, 0.5, 1e-3, 4.0).passive());
  // a faster loop renders a stiffer wall
  EXPECT_TRUE(passivity(8000.0, 0.5, 0.25e-3, 4.0).passive());
  const PassivityCheck too_damped = passivity(100.0, 5.0, 1e-3, 4.0);
  EXPECT_FALSE(too_damped.passive()) << "damping needs physical damping too";
  EXPECT_EQ(too_damped.max_stiffness_N_m, 0.0) << "no K is passive: never a negative bound";
  EXPECT_EQ(too_damped.physical_damping_N_s_m, 4.0) << "the b it assumed, to be stated";
  // the loop's delay d shrinks it: b > K (T/2 + d) + |B|
  EXPECT_NEAR(passive_stiffness_N_m(4.0, -0.5, 1e-3, 1e-3), 3.5 / 1.5e-3, 1e-9);
  EXPECT_NEAR(passive_stiffness_N_m(4.0, 0.5, 1e-3), ok.max_stiffness_N_m, 1e-9);
}

}  // namespace
}  // namespace falconry::engine
