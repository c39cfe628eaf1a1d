#include "app/device_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace falconry::app {
namespace {

using ::testing::HasSubstr;

TEST(DeviceConfig, ShippedDualFalconFileIsTheSeedGeometry) {
  devices::DualFalconGeometry g;  // all zero mounts
  const Status s = load_dual_falcon(asset_path("devices/dual_falcon.toml"), g);
  ASSERT_TRUE(s) << s.message();
  const devices::DualFalconGeometry seed = devices::seed_dual_falcon_geometry();
  EXPECT_EQ(g.handle_ratio, seed.handle_ratio);
  EXPECT_EQ(g.rigid_length_m, seed.rigid_length_m);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(g.falcons[i].device_R_falcon.isApprox(seed.falcons[i].device_R_falcon, 1e-12)) << i;
    EXPECT_LT((g.falcons[i].centre_m - seed.falcons[i].centre_m).norm(), 1e-4) << i;
    EXPECT_LT((g.falcons[i].extension_m - seed.falcons[i].extension_m).norm(), 1e-4) << i;
  }
}

TEST(DeviceConfig, TheConstraintComesFromTheSameFile) {
  devices::DualFalconGeometry g = devices::seed_dual_falcon_geometry();
  engine::SphericalConstraint c;
  c.radius_m = 0.0;
  c.stiffness_N_m = 0.0;
  ASSERT_TRUE(load_dual_falcon(asset_path("devices/dual_falcon.toml"), g, &c));
  EXPECT_EQ(c.radius_m, 0.223);
  EXPECT_EQ(c.stiffness_N_m, 1000.0);
  EXPECT_EQ(c.centre_m, Vec3(-0.210, 0.0, 0.0));
}

TEST(DeviceConfig, ShippedWristFileLoads) {
  devices::WristParams p;
  p.gear_ratio = 1;
  const Status s = load_falcon_wrist(asset_path("devices/falcon_wrist.toml"), p);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(p.gear_ratio, 19.0);
  EXPECT_EQ(p.offset_z_m, 0.035);
  EXPECT_EQ(p.joint_min_rad, Vec3(-2.0, -1.2, -2.5));
}

TEST(DeviceConfig, BadFilesSayWhatIsWrongAndChangeNothing) {
  const auto path = std::filesystem::temp_directory_path() / "falconry_device_config_test.toml";
  // the file's text, loaded by `load`, is refused with `expect` in its message
  const auto refused = [&](const std::string& text, const std::string& expect, auto load) {
    std::ofstream(path) << text;
    const Status s = load(path);
    EXPECT_FALSE(s) << text;
    EXPECT_THAT(s.message(), HasSubstr(expect)) << text;
  };
  devices::WristParams p;
  const devices::WristParams before = p;
  const auto wrist = [&](const std::filesystem::path& f) { return load_falcon_wrist(f, p); };
  refused("[motor]\ngear_ratio = 0.1\n", "motor.gear_ratio", wrist);
  refused("[joints]\nmin_rad = [1, 1, 1]\nmax_rad = [0, 0, 0]\n", "below", wrist);
  // a wrist that carries no current renders nothing; a counter counts whole counts
  refused("[motor]\nmax_current_A = 0.0\n", "motor.max_current_A = 0 is outside 0.01 to 30", wrist);
  refused("[motor]\ncounts_per_motor_rev = 1.5\n", "counts_per_motor_rev must be a whole number (got 1.5)", wrist);
  EXPECT_EQ(p.gear_ratio, before.gear_ratio);
  EXPECT_EQ(p.max_current_A, before.max_current_A);
  EXPECT_EQ(p.counts_per_motor_rev, before.counts_per_motor_rev);
  devices::DualFalconGeometry g;
  const auto stylus = [&](const std::filesystem::path& f) { return load_dual_falcon(f, g); };
  refused("[falcon3]\ncentre_m = [0, 0, 0]\n", "unknown key 'falcon3.centre_m'", stylus);
  refused("[falcon1]\nextension_m = [0, 0]\n", "array of 3 numbers", stylus);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace falconry::app
