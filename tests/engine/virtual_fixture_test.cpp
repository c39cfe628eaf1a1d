// Virtual fixtures through the runtime and a real (emulated) device: the
// constraint's force is a wrench like the scene's, so the force guard limits
// it and ramps it in.
#include "engine/virtual_fixture.hpp"

#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "devices/composite/dual_falcon_device.hpp"
#include "engine/haptic_runtime.hpp"
#include "tests/support/emulated_falcon.hpp"
#include "tests/support/function_task.hpp"
#include "tests/support/session.hpp"

namespace falconry::engine {
namespace {

using namespace falconry::devices;

TEST(SphericalConstraint, ZeroInsideAThousandNewtonsPerMetreOutside) {
  const SphericalConstraint c;
  EXPECT_EQ(c.force_N(Vec3::Zero()), Vec3::Zero()) << "the workspace centre is inside";
  EXPECT_EQ(c.force_N(Vec3(0.012, 0, 0)), Vec3::Zero()) << "13 mm toward the user is the surface";
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 dir = Vec3(n(rng), n(rng), n(rng)).normalized();
    const double depth = 0.001 * (1 + i % 10);
    const Vec3 f = c.force_N(c.centre_m + (c.radius_m + depth) * dir);
    EXPECT_NEAR(f.norm(), 1000.0 * depth, 1e-9);
    EXPECT_LT((f.normalized() + dir).norm(), 1e-12) << "along the normal, toward the centre";
    EXPECT_EQ(c.force_N(c.centre_m + (c.radius_m - depth) * dir), Vec3::Zero());
  }
}

TEST(StylusSphericalConstraint, IsEachFalconsConstraintAtItsJointAddedUpAtTheHandle) {
  const DualFalconGeometry g = seed_dual_falcon_geometry();
  const SphericalConstraint c;
  const StylusSphericalConstraint fixture(g, c);
  DeviceSample s;
  s.falcon_position_m = {Vec3(0.0, 0.01, 0.0), Vec3(0.0, 0.0, -0.01)};
  EXPECT_EQ(fixture.wrench(s).force_N, Vec3::Zero()) << "both grips inside their spheres";
  EXPECT_EQ(fixture.wrench(s).torque_Nm, Vec3::Zero());
  s.falcon_position_m = {Vec3(0.04, 0.0, 0.0), Vec3::Zero()};  // Falcon 1 pulled 27 mm past the surface
  const Wrench w = fixture.wrench(s);
  const StylusPose pose = stylus_pose(g, s.falcon_position_m[0], s.falcon_position_m[1]);
  const Vec3 f1 = g.falcons[0].device_R_falcon * c.force_N(s.falcon_position_m[0]);
  EXPECT_NEAR(f1.norm(), 27.0, 1e-9);
  EXPECT_LT((w.force_N - f1).norm(), 1e-12);
  EXPECT_LT((w.torque_Nm - (pose.joint_a_m - pose.handle_m).cross(f1)).norm(), 1e-12);
}

// Falcon 1's hand pulls its grip well past the sphere (to 40 mm toward the
// user, the surface is at 13 mm) while the scene asks for nothing: what the
// device renders is the constraint's wrench, ramped in over the first half
// second and held to the force limit, through the stylus and both Falcons.
TEST(StylusSphericalConstraint, ItsForceIsRampedAndLimitedLikeTheScenes) {
  SimulatedClock clock;
  testing::EmulatedFalcon a(clock, testing::strokes_then([](double) { return Vec3(0.04, 0.0, 0.0); }));
  testing::EmulatedFalcon b(clock, testing::strokes_then_hold());
  const DualFalconGeometry g = seed_dual_falcon_geometry();
  DualFalconDevice device({&a.driver, &b.driver}, g, testing::test_firmware());
  ASSERT_TRUE(device.start(clock));
  const StylusSphericalConstraint fixture(g, SphericalConstraint{});
  testing::FunctionTask nothing([](const DeviceSample&, double, double) { return Wrench{}; });
  RuntimeOptions o;
  o.limits.max_force_N = 3.0;
  o.limits.max_torque_Nm = 10.0;
  o.fixtures = {&fixture};
  HapticRuntime rt(clock, device, nothing, o);
  Status st;
  Recorder rec(testing::temp("fixture.csv"), {"t_s"}, st, 1, 10000);
  ASSERT_TRUE(st);
  rt.start(&rec);
  while (rt.running() && rt.latest().t_s < 6.0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  rt.stop();
  ASSERT_TRUE(rec.stop());
  int ramped = 0, limited = 0;
  for (const HapticSnapshot& s : rec.kept()) {
    DeviceSample at;
    at.falcon_position_m = s.falcon_position_m;
    const Wrench w = fixture.wrench(at);
    if (w.force_N.isZero()) {
      EXPECT_EQ(s.force_N, Vec3::Zero()) << "t = " << s.t_s;
      continue;
    }
    const double scale = std::min(1.0, 3.0 / w.force_N.norm()) * s.ramp;
    if (s.faults & kFaultSaturated) {
      // the Falcons' motors saturated: the whole wrench scaled, its direction kept
      EXPECT_LT((s.force_N.normalized() - w.force_N.normalized()).norm(), 1e-9) << "t = " << s.t_s;
      EXPECT_LE(s.force_N.norm(), scale * w.force_N.norm() + 1e-9);
      continue;
    }
    EXPECT_LT((s.force_N - scale * w.force_N).norm(), 1e-9) << "t = " << s.t_s;
    if (s.ramp < 0.9) ++ramped;
    if (w.force_N.norm() > 3.5 && s.ramp == 1.0) {
      ++limited;
      EXPECT_NEAR(s.force_N.norm(), 3.0, 1e-9);
    }
  }
  EXPECT_GT(ramped, 100) << "the constraint acts while the force ramps in";
  EXPECT_GT(limited, 500) << "and is held to the limit after";
  std::filesystem::remove(testing::temp("fixture.csv"));
}

}  // namespace
}  // namespace falconry::engine
