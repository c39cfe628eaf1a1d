#include "scenes/wall/virtual_wall.hpp"

#include <gtest/gtest.h>

#include "engine/safety.hpp"

namespace falconry::scenes {
namespace {

TEST(VirtualWall, NothingInFreeSpace) {
  VirtualWallParams w;
  const auto c = wall_force(w, Vec3(0.0, 0.03, 0.0), Vec3(-1.0, 0, 0));
  EXPECT_EQ(c.force_N, Vec3::Zero());
  EXPECT_EQ(c.penetration_m, 0.0);
}

TEST(VirtualWall, SpringAlongTheNormalInside) {
  VirtualWallParams w;
  w.damping_N_s_m = 0.0;
  const auto c = wall_force(w, Vec3(-0.023, 0.01, -0.02), Vec3::Zero());
  EXPECT_NEAR(c.penetration_m, 0.003, 1e-15);
  EXPECT_TRUE(c.force_N.isApprox(Vec3(2000.0 * 0.003, 0, 0)));
}

TEST(VirtualWall, DampsOnlyMotionIntoTheWall) {
  VirtualWallParams w;
  const Vec3 p(-0.021, 0, 0);
  const double spring = w.stiffness_N_m * 0.001;
  EXPECT_NEAR(wall_force(w, p, Vec3(-0.1, 0, 0)).force_N.x(), spring + w.damping_N_s_m * 0.1, 1e-9);
  EXPECT_NEAR(wall_force(w, p, Vec3(0.1, 0, 0)).force_N.x(), spring, 1e-9);
}

TEST(VirtualWall, AnyNormal) {
  VirtualWallParams w;
  w.normal = Vec3(0, 0, 2);  // a floor; the normal need not be unit length
  w.offset_m = -0.03;
  w.damping_N_s_m = 0;
  const auto c = wall_force(w, Vec3(0.01, 0.01, -0.035), Vec3::Zero());
  EXPECT_TRUE(c.force_N.isApprox(Vec3(0, 0, 10.0)));
}

}  // namespace
}  // namespace falconry::scenes

namespace falconry::scenes {
namespace {

// the shipped wall is one the panel's passivity line calls passive at 1 kHz,
// and stops being so where the bound says (KT/2 + |B| = b)
TEST(VirtualWall, TheShippedGainsArePassiveAtOneKilohertz) {
  const VirtualWallParams wall;
  const engine::PassivityCheck c = engine::passivity(wall.stiffness_N_m, wall.damping_N_s_m, 1e-3);
  EXPECT_TRUE(c.passive()) << "margin " << c.margin_N_s_m;
  EXPECT_GT(c.max_stiffness_N_m, wall.stiffness_N_m);
  EXPECT_FALSE(engine::passivity(c.max_stiffness_N_m * 1.01, wall.damping_N_s_m, 1e-3).passive());
}

}  // namespace
}  // namespace falconry::scenes
