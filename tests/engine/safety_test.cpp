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
  ForceGuard g(ForceLimits{8.9, milliseconds(500)});
  g.start(milliseconds(0));
  EXPECT_EQ(g.filter(Vec3(2, 0, 0), milliseconds(0)), Vec3::Zero());
  EXPECT_TRUE(g.filter(Vec3(2, 0, 0), milliseconds(250)).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(g.filter(Vec3(2, 0, 0), milliseconds(900)).isApprox(Vec3(2, 0, 0)));
}

TEST(ForceGuard, LimitsTheMagnitudeAndKeepsTheDirection) {
  ForceGuard g(ForceLimits{5.0, Nanos{0}});
  g.start(Nanos{0});
  const Vec3 f = g.filter(Vec3(6, 8, 0), milliseconds(1));
  EXPECT_NEAR(f.norm(), 5.0, 1e-12);
  EXPECT_TRUE(f.normalized().isApprox(Vec3(0.6, 0.8, 0)));
  EXPECT_EQ(g.limited_count(), 1u);
}

TEST(ForceGuard, NonFiniteForceIsZeroInTheSameTickAndLatches) {
  ForceGuard g(ForceLimits{8.9, Nanos{0}});
  g.start(Nanos{0});
  EXPECT_EQ(g.filter(Vec3(std::nan(""), 1, 1), milliseconds(1)), Vec3::Zero());
  EXPECT_TRUE(g.fault_latched());
  EXPECT_EQ(g.filter(Vec3(1, 1, 1), milliseconds(2)), Vec3::Zero()) << "latched";
  EXPECT_EQ(g.filter(Vec3(INFINITY, 0, 0), milliseconds(3)), Vec3::Zero());
  EXPECT_EQ(g.non_finite_count(), 2u);
  // clearing ramps in again from zero
  ForceGuard r(ForceLimits{8.9, milliseconds(100)});
  r.start(Nanos{0});
  (void)r.filter(Vec3(NAN, 0, 0), milliseconds(200));
  r.clear_fault(milliseconds(300));
  EXPECT_TRUE(r.filter(Vec3(4, 0, 0), milliseconds(350)).isApprox(Vec3(2, 0, 0)));
}

}  // namespace
}  // namespace falconry::engine
