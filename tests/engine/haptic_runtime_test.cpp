#include "engine/haptic_runtime.hpp"

#include "devices/composite/dual_falcon_device.hpp"
#include "devices/composite/falcon_wrist_device.hpp"
#include "devices/falcon/falcon_device.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <thread>

#include "devices/emulation/falcon_emulator.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "devices/wrist/wrist_emulator.hpp"
#include "core/clock.hpp"
#include "scenes/virtual_wall.hpp"
#include "tests/support/emulated_falcon.hpp"

namespace falconry::engine {
namespace {

using namespace falconry::devices;

using falconry::testing::EmulatedFalcon;

HandTrajectory hold_after_homing() { return falconry::testing::strokes_then_hold(); }

std::vector<std::uint8_t> image() { return falconry::testing::test_firmware(); }

void run_until(HapticRuntime& rt, double t_s) {
  while (rt.running() && rt.latest().t_s < t_s) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

std::filesystem::path csv(const char* name) { return std::filesystem::temp_directory_path() / name; }

TEST(HapticRuntime, RendersASceneOnItsOwnThreadAndEndsAtZero) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, homing_stroke_then(exploring_circle()));
  FalconDevice device(f.driver, image());
  ASSERT_TRUE(device.start(clock));
  scenes::VirtualWallParams wall;
  HapticRuntime rt(clock, device, [&](const DeviceSample& s, double, double) {
    return Wrench{scenes::wall_force(wall, s.position_m, s.velocity_m_s).force_N, Vec3::Zero()};
  });
  Status st;
  Recorder rec(csv("falconry_runtime_wall.csv"), {"t_s", "fx_N"}, st, 1, 100000);
  ASSERT_TRUE(st);
  rt.start(&rec);
  run_until(rt, 4.0);
  EXPECT_TRUE(rt.running());
  rt.stop();
  ASSERT_TRUE(rec.stop());
  EXPECT_FALSE(rt.running());
  const LoopSummary sum = rt.summary();
  EXPECT_GE(sum.ticks, 4000u);
  double peak = 0.0;
  for (const HapticSnapshot& s : rec.kept()) peak = std::max(peak, s.force_N.x());
  EXPECT_GT(peak, 3.0) << "the hand pushed into the wall and felt it";
  EXPECT_EQ(f.emulator.motor_torque_Nm(), Vec3::Zero()) << "stopping leaves the motors at zero";
  EXPECT_EQ(f.driver.state().phase, FalconPhase::homed);
  std::filesystem::remove(csv("falconry_runtime_wall.csv"));
}

TEST(HapticRuntime, AStopRightAfterStartIsNeverLost) {
  // stop() may come before the new thread reaches its loop; it must still end it
  SimulatedClock clock;
  EmulatedFalcon f(clock, hold_after_homing());
  FalconDevice device(f.driver, image());
  ASSERT_TRUE(device.start(clock));
  std::atomic<int> rounds{0};
  std::thread worker([&] {
    for (int i = 0; i < 100; ++i) {
      HapticRuntime rt(clock, device, [](const DeviceSample&, double, double) { return Wrench{}; });
      rt.start();
      rt.stop();  // a lost stop hangs here
      if (!device.start(clock)) return;  // the runtime stopped the device; bring it up again
      ++rounds;
    }
  });
  for (int i = 0; i < 200 && rounds.load() < 100; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (rounds.load() < 100) {
    ADD_FAILURE() << "a stop was lost: round " << rounds.load() << " never ended";
    worker.detach();
    std::_Exit(1);  // the loop cannot be ended from here
  }
  worker.join();
}

TEST(HapticRuntime, ANonFiniteWrenchIsZeroInTheSameTick) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, hold_after_homing());
  FalconDevice device(f.driver, image());
  ASSERT_TRUE(device.start(clock));
  HapticRuntime rt(clock, device, [](const DeviceSample&, double t, double) {
    return Wrench{t < 1.0 ? Vec3(1.0, 0, 0) : Vec3(NAN, 0, 0), Vec3::Zero()};
  });
  Status st;
  Recorder rec(csv("falconry_runtime_nan.csv"), {"t_s"}, st, 1, 100000);
  ASSERT_TRUE(st);
  rt.start(&rec);
  run_until(rt, 1.5);
  rt.stop();
  ASSERT_TRUE(rec.stop());
  bool seen_before = false, checked = false;
  for (const HapticSnapshot& s : rec.kept()) {
    if (s.t_s < 1.0 && s.t_s > 0.6) seen_before = seen_before || s.force_N.x() > 0.5;
    if (s.t_s >= 1.0) {
      EXPECT_EQ(s.force_N, Vec3::Zero()) << "at t = " << s.t_s;
      EXPECT_TRUE(s.faults & kFaultNonFiniteWrench);
      checked = true;
    }
  }
  EXPECT_TRUE(seen_before);
  EXPECT_TRUE(checked);
  EXPECT_EQ(rt.guard().non_finite_count() > 0, true);
  EXPECT_EQ(f.emulator.motor_torque_Nm(), Vec3::Zero());
  std::filesystem::remove(csv("falconry_runtime_nan.csv"));
}

TEST(HapticRuntime, TheStylusRendersATorqueWithBothFalcons) {
  SimulatedClock clock;
  EmulatedFalcon a(clock, hold_after_homing()), b(clock, hold_after_homing());
  DualFalconDevice device({&a.driver, &b.driver}, seed_dual_falcon_geometry(), image());
  ASSERT_TRUE(device.start(clock));
  HapticRuntime rt(clock, device, [](const DeviceSample&, double, double) {
    return Wrench{Vec3::Zero(), Vec3(0.0, 0.15, 0.0)};  // a torque about y: tilt the stylus
  });
  rt.start();
  run_until(rt, 8.0);
  const HapticSnapshot s = rt.latest();
  rt.stop();
  EXPECT_FALSE(s.faults & kFaultKinematics);
  EXPECT_LT(s.force_N.norm(), 1e-9) << "a pure torque";
  EXPECT_NEAR(s.torque_Nm.y(), 0.15, 1e-9);
  int moving_1 = 0, moving_2 = 0;
  for (int i = 0; i < 3; ++i) {
    moving_1 += s.motor_commands[static_cast<std::size_t>(i)] != 0;
    moving_2 += s.motor_commands[static_cast<std::size_t>(3 + i)] != 0;
  }
  // a torque about y across the vertical stylus is a couple: +x at joint A, -x at joint B
  EXPECT_GT(moving_1, 0);
  EXPECT_GT(moving_2, 0);
  EXPECT_EQ(a.emulator.motor_torque_Nm(), Vec3::Zero());
  EXPECT_EQ(b.emulator.motor_torque_Nm(), Vec3::Zero());
}

TEST(HapticRuntime, TheWristRendersTorqueWhileTheFalconRendersForce) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, hold_after_homing());
  WristParams params;
  WristEmulator wrist_emulator(params, clock);
  WristDriver wrist(params, wrist_emulator);
  FalconWristDevice device(f.driver, wrist, params, image());
  ASSERT_TRUE(device.start(clock));
  // a torque about the device's x, which is z of frame F: only joint 5 at the home pose
  HapticRuntime rt(clock, device, [](const DeviceSample&, double, double) {
    return Wrench{Vec3::Zero(), Vec3(0.02, 0.0, 0.0)};
  });
  rt.start();
  run_until(rt, 7.0);
  const HapticSnapshot s = rt.latest();
  rt.stop();
  EXPECT_EQ(s.joint_torque_Nm[3], 0.0) << "joint 4";
  EXPECT_NEAR(s.joint_torque_Nm[4], 0.02, 1e-3) << "joint 5";
  EXPECT_NEAR(s.torque_Nm.x(), 0.02, 1e-9);
  EXPECT_EQ(s.motor_commands[0], 0) << "no force, no Falcon torque";
  EXPECT_EQ(wrist_emulator.current_A(), Vec3::Zero()) << "stopping leaves the wrist at zero";
  EXPECT_EQ(f.emulator.motor_torque_Nm(), Vec3::Zero());
}

// a device whose positions are valid only on the ticks `valid` says
class ScriptedValidity final : public HapticDevice {
 public:
  explicit ScriptedValidity(std::function<bool(int)> valid) : valid_(std::move(valid)) {}
  std::string name() const override { return "scripted validity"; }
  int degrees_of_freedom() const override { return 3; }
  Status start(Clock&) override { return Status::ok(); }
  void stop() override {}
  void read(Nanos) override { sample_.valid = valid_(reads_++); }
  void write(const Vec3& f, const Vec3&) override { output_.force_N = f; }
  const DeviceSample& sample() const override { return sample_; }
  const DeviceOutput& output() const override { return output_; }
  bool connected() const override { return true; }

 private:
  std::function<bool(int)> valid_;
  int reads_ = 0;
  DeviceSample sample_;
  DeviceOutput output_;
};

TEST(HapticRuntime, NoPositionInTheFirstTicksIsStartingButALostPositionIsAFault) {
  for (int lose = 0; lose < 2; ++lose) {
    SimulatedClock clock;
    // valid from tick 2; with `lose`, invalid again on ticks 100 to 109
    ScriptedValidity device([lose](int i) { return i >= 2 && !(lose && i >= 100 && i < 110); });
    HapticRuntime rt(clock, device, [](const DeviceSample&, double, double) { return Wrench{}; });
    rt.start();
    run_until(rt, 0.3);
    const HapticSnapshot s = rt.latest();
    rt.stop();
    EXPECT_EQ(s.fault_count, lose ? 1u : 0u) << (lose ? "the lost position counts once" : "starting is no fault");
  }
}

}  // namespace
}  // namespace falconry::engine
