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
#include "scenes/wall/virtual_wall.hpp"
#include "tests/support/emulated_falcon.hpp"
#include "tests/support/function_task.hpp"
#include "tests/support/session.hpp"

namespace falconry::engine {
namespace {

using namespace falconry::devices;

using falconry::testing::EmulatedFalcon;
using falconry::testing::FunctionTask;

HandTrajectory hold_after_homing() { return falconry::testing::strokes_then_hold(); }

std::vector<std::uint8_t> image() { return falconry::testing::test_firmware(); }

// The 6-DOF device: an emulated Falcon held still after homing, and an emulated wrist
struct EmulatedSixDof {
  explicit EmulatedSixDof(SimulatedClock& clock, const WristEmulatorOptions& options = {})
      : f(clock, hold_after_homing()), wrist_emulator(params, clock, options), wrist(params, wrist_emulator),
        device(f.driver, wrist, params, image()) {}
  EmulatedFalcon f;
  WristParams params;
  WristEmulator wrist_emulator;
  WristDriver wrist;
  FalconWristDevice device;
};

void run_until(HapticRuntime& rt, double t_s) {
  while (rt.running() && rt.latest().t_s < t_s) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

std::filesystem::path csv(const char* name) { return falconry::testing::temp(name); }

TEST(HapticRuntime, RendersASceneOnItsOwnThreadAndEndsAtZero) {
  SimulatedClock clock;
  EmulatedFalcon f(clock, homing_stroke_then(exploring_circle()));
  FalconDevice device(f.driver, image());
  ASSERT_TRUE(device.start(clock));
  scenes::VirtualWallParams wall;
  FunctionTask task([&](const DeviceSample& s, double, double) {
    return Wrench{scenes::wall_force(wall, s.position_m, s.velocity_m_s).force_N, Vec3::Zero()};
  });
  HapticRuntime rt(clock, device, task);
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
      FunctionTask task([](const DeviceSample&, double, double) { return Wrench{}; });
      HapticRuntime rt(clock, device, task);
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
  FunctionTask task([](const DeviceSample&, double t, double) {
    return Wrench{t < 1.0 ? Vec3(1.0, 0, 0) : Vec3(NAN, 0, 0), Vec3::Zero()};
  });
  HapticRuntime rt(clock, device, task);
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
  FunctionTask task([](const DeviceSample&, double, double) {
    return Wrench{Vec3::Zero(), Vec3(0.0, 0.15, 0.0)};  // a torque about y: tilt the stylus
  });
  HapticRuntime rt(clock, device, task);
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
  // the first Falcon's reports from before the second one homed are dropped,
  // not taken as its pose and then found implausible
  EXPECT_EQ(a.driver.state().rejected_reports, 0u);
  EXPECT_EQ(b.driver.state().rejected_reports, 0u);
  EXPECT_EQ(s.device_fault_count, 0u);
}


TEST(HapticRuntime, TheWristRendersTorqueWhileTheFalconRendersForce) {
  SimulatedClock clock;
  EmulatedSixDof six(clock);
  ASSERT_TRUE(six.device.start(clock));
  // a torque about the device's x, which is z of frame F: only joint 5 at the home pose
  FunctionTask task([](const DeviceSample&, double, double) {
    return Wrench{Vec3::Zero(), Vec3(0.02, 0.0, 0.0)};
  });
  HapticRuntime rt(clock, six.device, task);
  rt.start();
  run_until(rt, 7.0);
  const HapticSnapshot s = rt.latest();
  rt.stop();
  EXPECT_EQ(s.joint_torque_Nm[3], 0.0) << "joint 4";
  EXPECT_NEAR(s.joint_torque_Nm[4], 0.02, 1e-3) << "joint 5";
  EXPECT_NEAR(s.torque_Nm.x(), 0.02, 1e-9);
  EXPECT_EQ(s.motor_commands[0], 0) << "no force, no Falcon torque";
  EXPECT_EQ(six.wrist_emulator.current_A(), Vec3::Zero()) << "stopping leaves the wrist at zero";
  EXPECT_EQ(six.f.emulator.motor_torque_Nm(), Vec3::Zero());
}

// a device whose positions are valid, and whose reads say ok, error or
// disconnected, on the ticks its scripts say; it renders what it is given
class ScriptedDevice final : public HapticDevice {
 public:
  explicit ScriptedDevice(std::function<bool(int)> valid,
                          std::function<DeviceStatus(int)> status = [](int) { return DeviceStatus::ok; })
      : valid_(std::move(valid)), status_(std::move(status)) {}
  std::string name() const override { return "scripted device"; }
  int degrees_of_freedom() const override { return 6; }
  using HapticDevice::start;
  Status start(Clock&, const StartProgress&) override { return Status::ok(); }
  void stop() override { ++stops; }
  DeviceStatus read(Nanos) override {
    const int i = reads_++;
    sample_.valid = valid_(i);
    return status_(i);
  }
  DeviceStatus write(const Vec3& f, const Vec3& t) override {
    output_.force_N = f;
    output_.torque_Nm = t;
    return DeviceStatus::ok;
  }
  const DeviceSample& sample() const override { return sample_; }
  const DeviceOutput& output() const override { return output_; }
  void clear_faults() override { ++clears; }
  int reads() const { return reads_; }

  std::atomic<int> clears{0};
  int stops = 0;

 private:
  std::function<bool(int)> valid_;
  std::function<DeviceStatus(int)> status_;
  int reads_ = 0;
  DeviceSample sample_;
  DeviceOutput output_;
};

TEST(HapticRuntime, NoPositionInTheFirstTicksIsStartingButALostPositionIsAFault) {
  for (int lose = 0; lose < 2; ++lose) {
    SimulatedClock clock;
    // valid from tick 2; with `lose`, invalid again on ticks 100 to 109
    ScriptedDevice device([lose](int i) { return i >= 2 && !(lose && i >= 100 && i < 110); });
    FunctionTask task([](const DeviceSample&, double, double) { return Wrench{}; });
    HapticRuntime rt(clock, device, task);
    rt.start();
    run_until(rt, 0.3);
    const HapticSnapshot s = rt.latest();
    rt.stop();
    EXPECT_EQ(s.fault_count, lose ? 1u : 0u) << (lose ? "the lost position counts once" : "starting is no fault");
  }
}

// a simulated run that ends by itself after `t_s` and waits for its
// recorder: every row kept, however slowly this thread is scheduled (a loaded
// machine once lost 1783 rows racing past the time asked for)
RuntimeOptions kept_for(double t_s) {
  RuntimeOptions o;
  o.duration = from_seconds(t_s);
  o.wait_for_recorder = true;
  return o;
}

std::vector<HapticSnapshot> run_and_keep(HapticRuntime& rt) {
  Status st;
  const auto path = csv("falconry_runtime_scripted.csv");
  Recorder rec(path, {"t_s"}, st, 1, 100000);
  EXPECT_TRUE(st);
  rt.start(&rec);
  while (rt.running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  rt.stop();
  const Status stopped = rec.stop();
  EXPECT_TRUE(stopped) << stopped.message();
  std::filesystem::remove(path);
  return rec.kept();
}

// a zero command is never cut to the Falcons' range: the stylus' first tick,
// before it had a pose, said "saturated"
TEST(HapticRuntime, TheStylusSaysNothingIsSaturatedBeforeItHasAPose) {
  SimulatedClock clock;
  EmulatedFalcon a(clock, hold_after_homing()), b(clock, hold_after_homing());
  DualFalconDevice device({&a.driver, &b.driver}, seed_dual_falcon_geometry(), image());
  ASSERT_TRUE(device.start(clock));
  FunctionTask task([](const DeviceSample&, double, double) { return Wrench{Vec3(0.5, 0, 0), Vec3::Zero()}; });
  HapticRuntime rt(clock, device, task, kept_for(0.2));
  const std::vector<HapticSnapshot> kept = run_and_keep(rt);
  ASSERT_FALSE(kept.empty());
  for (const HapticSnapshot& k : kept) EXPECT_EQ(k.faults & kFaultSaturated, 0u) << "tick " << k.tick;
}

TEST(HapticRuntime, ADeviceErrorIsZeroForceAndOneCountedFaultWhileItLastsThenTheForceRampsBackIn) {
  SimulatedClock clock;
  ScriptedDevice device([](int) { return true; },
                        [](int i) { return i >= 700 && i < 710 ? DeviceStatus::error : DeviceStatus::ok; });
  FunctionTask push([](const DeviceSample&, double, double) { return Wrench{Vec3(1.0, 0, 0), Vec3::Zero()}; });
  HapticRuntime rt(clock, device, push, kept_for(1.5));  // a 500 ms ramp
  int during = 0;
  double last = 0.0, largest_step = 0.0;
  for (const HapticSnapshot& s : run_and_keep(rt)) {
    if (s.tick >= 700 && s.tick < 710) {
      ++during;
      EXPECT_EQ(s.force_N, Vec3::Zero()) << "tick " << s.tick;
      EXPECT_TRUE(s.faults & kFaultDevice);
      EXPECT_EQ(s.fault_count, 1u);
    } else if (s.tick >= 710) {
      EXPECT_EQ(s.faults & kFaultDevice, 0u);
      // the well device's force comes back from zero along the ramp, not in a step
      EXPECT_NEAR(s.force_N.x(), std::min(1.0, double(s.tick - 710) / 500.0), 1e-9) << "tick " << s.tick;
      largest_step = std::max(largest_step, s.force_N.x() - last);
    }
    last = s.force_N.x();
  }
  EXPECT_EQ(during, 10);
  EXPECT_LE(largest_step, 1.0 / 500.0 + 1e-9);
  EXPECT_EQ(rt.device_status(), DeviceStatus::ok);
  // passed, and still named
  EXPECT_EQ(rt.fault_count(), 1u);
  EXPECT_EQ(rt.faults_seen(), kFaultDevice);
  EXPECT_EQ(fault_text(rt.faults_seen()), " device-error(zero force while it lasts; a latched one waits for clear fault)");
}

// Faults injected from the task, on the haptic thread: the emulators are the
// haptic thread's alone while the runtime runs.
struct Recovery {
  int during = 0, zero_during = 0;
  double first_ramp_after = -1.0;
  double largest_force_step_after_N = 0.0;
  HapticSnapshot last;
  std::uint32_t faults_seen = 0;
};

Recovery watch_recovery(const std::vector<HapticSnapshot>& kept, double from_s, double until_s) {
  Recovery r;
  double previous = 0.0;
  bool after = false;
  for (const HapticSnapshot& s : kept) {
    // from the third silent tick on (one late reply keeps the force, the second is zero)
    if (s.t_s >= from_s + 0.0025 && s.t_s < until_s) {
      ++r.during;
      r.faults_seen |= s.device_faults;
      bool zero = s.force_N == Vec3::Zero() && s.torque_Nm == Vec3::Zero();
      for (const auto c : s.motor_commands) zero = zero && c == 0;
      r.zero_during += zero;
    }
    if (s.t_s >= until_s && s.device_faults == 0 && !after) {
      after = true;
      r.first_ramp_after = s.ramp;
    }
    if (after) r.largest_force_step_after_N = std::max(r.largest_force_step_after_N, std::abs(s.force_N.norm() - previous));
    previous = s.force_N.norm();
    r.last = s;
  }
  return r;
}

// the whole device at zero through a part's silence, then the force ramped in
// from zero, and no fault left
void expect_zero_then_ramp(const Recovery& r, int silent_ticks) {
  EXPECT_GT(r.during, silent_ticks);
  EXPECT_EQ(r.zero_during, r.during) << "every part at zero, not only the silent one";
  EXPECT_TRUE(r.faults_seen & kDeviceFaultSilent);
  EXPECT_GE(r.first_ramp_after, 0.0);
  EXPECT_LT(r.first_ramp_after, 0.05) << "the force ramps in from zero when the part answers";
  EXPECT_EQ(r.last.device_faults, 0u);
  EXPECT_GE(r.last.device_fault_count, 1u);
}

TEST(HapticRuntime, TheStylusIsAtZeroWhileOneOfItsFalconsIsSilentAndRampsBackWhenItAnswers) {
  SimulatedClock clock;
  EmulatedFalcon a(clock, hold_after_homing()), b(clock, hold_after_homing());
  DualFalconDevice device({&a.driver, &b.driver}, seed_dual_falcon_geometry(), image());
  ASSERT_TRUE(device.start(clock));
  FunctionTask task([&](const DeviceSample&, double t_s, double) {
    b.emulator.faults().stalled = t_s >= 1.0 && t_s < 1.1;  // 100 ms, under the 500 ms timeout
    return Wrench{Vec3(1.0, 0.0, 0.0), Vec3(0.0, 0.1, 0.0)};
  });
  HapticRuntime rt(clock, device, task, kept_for(2.0));
  const Recovery r = watch_recovery(run_and_keep(rt), 1.0, 1.1);
  expect_zero_then_ramp(r, 90);
  EXPECT_LT(r.largest_force_step_after_N, 0.01) << "no step: 500 ms of ramp";
  EXPECT_NEAR(r.last.ramp, 1.0, 1e-9);
  EXPECT_NEAR(r.last.force_N.x(), 1.0, 1e-6) << "all of it again";
  EXPECT_EQ(rt.device_status(), DeviceStatus::ok);
  EXPECT_EQ(b.driver.state().resyncs, 1u);
}

TEST(HapticRuntime, TheSixDofDeviceIsAtZeroWhileItsWristIsSilentAndRecoversWithoutTheUser) {
  SimulatedClock clock;
  EmulatedSixDof six(clock);
  ASSERT_TRUE(six.device.start(clock));
  FunctionTask task([&](const DeviceSample&, double t_s, double) {
    six.wrist_emulator.faults().stalled = t_s >= 1.0 && t_s < 1.05;  // its 5 ms watchdog trips
    return Wrench{Vec3(1.0, 0.0, 0.0), Vec3(0.02, 0.0, 0.0)};
  });
  HapticRuntime rt(clock, six.device, task, kept_for(2.0));
  const Recovery r = watch_recovery(run_and_keep(rt), 1.0, 1.05);
  expect_zero_then_ramp(r, 40);  // the Falcon too, while the wrist is silent
  EXPECT_LT(r.largest_force_step_after_N, 0.01) << "no step: 500 ms of ramp";
  EXPECT_EQ(six.wrist.state().watchdog_clears, 1u) << "the watchdog's latch cleared by the driver";
  EXPECT_NEAR(r.last.torque_Nm.x(), 0.02, 1e-6) << "torque again, without a clear from the user";
  EXPECT_NEAR(r.last.force_N.x(), 1.0, 1e-6);
}

// A fault that needs the user's clear (the wrist's overcurrent) outlasts a
// loop stall: the stall's ramp-in is not a clear. After the user's clear the
// torque ramps in again.
TEST(HapticRuntime, AnOvercurrentStaysLatchedThroughALoopStallUntilTheUserClearsIt) {
  SimulatedClock clock;
  EmulatedSixDof six(clock);
  ASSERT_TRUE(six.device.start(clock));
  bool tripped = false, stalled = false;
  FunctionTask task([&](const DeviceSample&, double t_s, double) {
    if (t_s >= 0.8 && !tripped) tripped = six.wrist_emulator.faults().overcurrent = true;
    if (t_s >= 1.0 && !stalled) {
      stalled = true;
      clock.advance(std::chrono::milliseconds(20));  // the next period is 21 ms
    }
    return Wrench{Vec3(1.0, 0.0, 0.0), Vec3(0.02, 0.0, 0.0)};
  });
  HapticRuntime rt(clock, six.device, task);
  rt.start();
  run_until(rt, 1.8);
  const HapticSnapshot latched = rt.latest();
  EXPECT_TRUE(latched.device_faults & kDeviceFaultWristOvercurrent) << "0.8 s after the stall";
  EXPECT_EQ(latched.torque_Nm, Vec3::Zero());
  // the simulated loop runs on while this thread looks: time the clear by it
  const double t_clear = rt.latest().t_s;
  rt.clear_fault();
  run_until(rt, t_clear + 0.7);  // the clear, then the 500 ms ramp
  const HapticSnapshot cleared = rt.latest();
  rt.stop();
  EXPECT_EQ(rt.guard().stall_count(), 1u);
  EXPECT_EQ(cleared.device_faults & kDeviceFaultWristOvercurrent, 0u);
  EXPECT_NEAR(cleared.torque_Nm.x(), 0.02, 1e-6) << "the torque back after the clear and its ramp";
  // cleared, and still named: the panel and the exit report say which came up
  EXPECT_TRUE(cleared.device_faults_seen & kDeviceFaultWristOvercurrent);
  EXPECT_TRUE(cleared.faults_seen & kFaultLoopStall);
  EXPECT_EQ(cleared.faults_seen & kFaultLimited, 0u) << "a limit reached is not a fault";
  EXPECT_EQ(rt.faults_seen(), cleared.faults_seen);
  EXPECT_GE(rt.device_fault_count(), 1u);
  EXPECT_TRUE(rt.device_faults_seen() & kDeviceFaultWristOvercurrent);
}

// The CSV shows, tick by tick, what the report counts: a wrench cut to its
// limit (not a fault) and a loop stall (a fault, once)
TEST(HapticRuntime, EachTickSaysWhetherItsWrenchWasLimitedOrItCameAfterAStall) {
  SimulatedClock clock;
  ScriptedDevice device([](int) { return true; });
  bool stalled = false;
  FunctionTask push([&](const DeviceSample&, double t_s, double) {
    if (t_s >= 1.0 && !stalled) {
      stalled = true;
      clock.advance(std::chrono::milliseconds(20));
    }
    return Wrench{Vec3(t_s < 0.5 ? 1.0 : 20.0, 0, 0), Vec3::Zero()};  // then beyond 8.9 N
  });
  HapticRuntime rt(clock, device, push, kept_for(1.5));
  int limited_ticks = 0, stall_ticks = 0;
  HapticSnapshot last;
  for (const HapticSnapshot& s : run_and_keep(rt)) {
    const bool limited = s.faults & kFaultLimited;
    EXPECT_EQ(limited, s.t_s >= 0.5) << "tick " << s.tick;
    limited_ticks += limited;
    stall_ticks += (s.faults & kFaultLoopStall) != 0;
    last = s;
  }
  EXPECT_EQ(stall_ticks, 1);
  EXPECT_EQ(last.fault_count, 1u) << "the stall; a limit is not a fault";
  EXPECT_EQ(std::uint64_t(limited_ticks), rt.guard().limited_count());
  EXPECT_EQ(rt.guard().stall_count(), 1u);
}

// The 6-DOF device has no pose until its wrist has reported its joints:
// before, a sample was valid as soon as the Falcon had a position, with the
// wrist's joints at zero, 0.9 rad from its home, and the ball and beam took
// its level from that first sample (its plate then sat at its stop)
TEST(HapticRuntime, TheSixDofDeviceHasNoPoseUntilItsWristHasReported) {
  SimulatedClock clock;
  WristEmulatorOptions slow;
  slow.initial_q_rad = WristParams{}.home_rad;  // at rest at its home, as the rig starts it
  slow.reply_latency = std::chrono::milliseconds(20);  // its first state comes 20 ms after the first command
  EmulatedSixDof six(clock, slow);
  ASSERT_TRUE(six.device.start(clock));
  int reads = 0;
  while (reads < 200) {
    clock.advance(std::chrono::milliseconds(1));
    six.device.read(clock.now());
    six.device.write(Vec3::Zero(), Vec3::Zero());
    ++reads;
    if (six.device.sample().valid) break;
  }
  ASSERT_TRUE(six.device.sample().valid);
  EXPECT_GE(reads, 15) << "no pose before the wrist's first state";
  EXPECT_LT(Eigen::AngleAxisd(six.device.sample().orientation).angle(), 1e-3)
      << "the first pose is the wrist's home (identity), not its joints at zero";
}

TEST(HapticRuntime, ADisconnectedDeviceEndsTheLoopAtZeroAndSaysSo) {
  SimulatedClock clock;
  ScriptedDevice device([](int) { return true; },
                        [](int i) { return i >= 300 ? DeviceStatus::disconnected : DeviceStatus::ok; });
  FunctionTask push([](const DeviceSample&, double, double) { return Wrench{Vec3(1.0, 0, 0), Vec3::Zero()}; });
  HapticRuntime rt(clock, device, push);
  rt.start();
  for (int i = 0; i < 2000 && rt.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_FALSE(rt.running()) << "the loop ends by itself";
  rt.stop();
  EXPECT_EQ(rt.device_status(), DeviceStatus::disconnected);
  EXPECT_EQ(device.reads(), 301);
  EXPECT_EQ(device.output().force_N, Vec3::Zero()) << "the last write was zero";
  EXPECT_EQ(device.stops, 1);
}

TEST(HapticRuntime, ClearFaultReachesTheDeviceAndPublishedParamsTheTaskBetweenTicks) {
  SimulatedClock clock;
  ScriptedDevice device([](int) { return true; });
  FunctionTask task([](const DeviceSample&, double, double) { return Wrench{}; });
  HapticRuntime rt(clock, device, task);
  rt.start();
  run_until(rt, 0.1);
  ParamValues v{};
  v[2] = 42.0;
  rt.publish_params(v);
  rt.clear_fault();
  while (rt.running() && rt.latest().params_applied == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  run_until(rt, rt.latest().t_s + 0.01);
  rt.stop();
  EXPECT_EQ(task.applied, 1);
  EXPECT_EQ(task.last_params[2], 42.0);
  EXPECT_EQ(rt.latest().params_applied, 1u);
  EXPECT_EQ(device.clears.load(), 1);
}

}  // namespace
}  // namespace falconry::engine
