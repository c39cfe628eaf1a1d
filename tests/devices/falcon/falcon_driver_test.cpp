#include "devices/falcon/falcon_driver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "devices/emulation/falcon_emulator.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "core/clock.hpp"
#include "engine/haptic_loop.hpp"
#include "scenes/wall/virtual_wall.hpp"

namespace falconry::devices {
namespace {

using ::testing::HasSubstr;
using std::chrono::milliseconds;

std::vector<std::uint8_t> image() { return std::vector<std::uint8_t>(1000, 0x5A); }

// A driver on an emulated Falcon, held by a scripted hand, on a simulated clock.
class DriverTest : public ::testing::Test {
 protected:
  FalconModel model;
  SimulatedClock clock;
  std::unique_ptr<FalconEmulator> emulator;
  std::unique_ptr<ScriptedHand> hand;
  std::unique_ptr<FalconDriver> driver;

  void make(HandTrajectory trajectory = homing_stroke_then(exploring_circle()), EmulatorOptions options = {}) {
    emulator = std::make_unique<FalconEmulator>(model, clock, options);
    hand = std::make_unique<ScriptedHand>(model, std::move(trajectory), clock.now());
    emulator->set_actor(hand.get());
    driver = std::make_unique<FalconDriver>(model, *emulator);
  }

  void bring_up() {
    ASSERT_TRUE(driver->load_firmware(image()));
    const Status h = driver->home(clock);
    ASSERT_TRUE(h) << h.message();
    ASSERT_TRUE(driver->activate());
    // the first read drops the reports from before the loop; the second has a pose
    run_ticks(2);
    ASSERT_TRUE(driver->state().position_valid);
  }

  // n ticks at 1 kHz: read, force from `force_of`, write
  template <class F>
  void run_ticks(int n, F&& force_of) {
    for (int k = 0; k < n; ++k) {
      clock.advance(milliseconds(1));
      driver->read(clock.now());
      driver->write(force_of(driver->state()));
    }
  }
  void run_ticks(int n) {
    run_ticks(n, [](const FalconState&) { return Vec3::Zero(); });
  }
};

TEST_F(DriverTest, LifecycleRefusesForcesBeforeHoming) {
  make();
  EXPECT_FALSE(driver->home(clock)) << "homing needs firmware";
  ASSERT_TRUE(driver->load_firmware(image()));
  EXPECT_EQ(driver->state().phase, FalconPhase::firmware_ready);
  const Status s = driver->activate();
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("homed first"));
}

TEST_F(DriverTest, SkipsTheDownloadWhenFirmwareAlreadyRuns) {
  EmulatorOptions o;
  o.firmware_preloaded = true;
  make(homing_stroke_then(exploring_circle()), o);
  ASSERT_TRUE(driver->load_firmware(image()));
  EXPECT_EQ(emulator->image_bytes_received(), 1u) << "no image was sent";
}

TEST_F(DriverTest, HomingFollowsTheStrokeAndShowsItOnTheLeds) {
  make();
  ASSERT_TRUE(driver->load_firmware(image()));
  std::vector<HomingProgress> progress;
  std::set<std::uint8_t> leds_seen;
  const Status h = driver->home(clock, HomingOptions{}, [&](const HomingProgress& p) {
    progress.push_back(p);
    leds_seen.insert(emulator->leds());
  });
  ASSERT_TRUE(h) << h.message();
  EXPECT_TRUE(emulator->homed()[0] && emulator->homed()[1] && emulator->homed()[2]);
  EXPECT_TRUE(leds_seen.count(kLedRed)) << "red blinks while waiting";
  EXPECT_EQ(emulator->leds(), kLedGreen);
  EXPECT_FALSE(emulator->homing_mode()) << "the last packet leaves homing mode";
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(progress.back().homed[0] && progress.back().homed[1] && progress.back().homed[2]);
  EXPECT_EQ(driver->state().phase, FalconPhase::homed);
}

TEST_F(DriverTest, HomingTimesOutWhenNobodyMovesTheGrip) {
  make([](double) { return Vec3(0.0, 0.0, 0.0); });  // a hand that holds the grip still
  ASSERT_TRUE(driver->load_firmware(image()));
  HomingOptions o;
  o.timeout = std::chrono::seconds(2);
  const Status h = driver->home(clock, o);
  ASSERT_FALSE(h);
  EXPECT_THAT(h.message(), HasSubstr("axis 1, 2, 3 never reported homed"));
  EXPECT_THAT(h.message(), HasSubstr("Pull the grip"));
}

TEST_F(DriverTest, MeasuredPositionIsTheMechanismsToAnEncoderCount) {
  make();
  bring_up();
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    run_ticks(1);
    const FalconState& s = driver->state();
    ASSERT_TRUE(s.position_valid);
    worst = std::max(worst, (s.position_mech_m - emulator->mechanism().position_mech_m()).norm());
  }
  // one count is 0.64 mrad of arm; with |dx/dtheta| < 0.1 m/rad and a tick of
  // motion between sample and report, well under a millimetre
  EXPECT_LT(worst, 1.0e-3);
  EXPECT_EQ(driver->state().fk_failures, 0u);
  EXPECT_EQ(driver->state().rejected_reports, 0u) << "a clean wire has no implausible report";
}

TEST_F(DriverTest, TenThousandClosedLoopTicksAgainstAVirtualWall) {
  make();
  bring_up();
  scenes::VirtualWallParams wall;
  double max_penetration = 0.0, max_force = 0.0;
  int in_contact = 0;
  run_ticks(10000, [&](const FalconState& s) {
    if (!s.position_valid) return Vec3(Vec3::Zero());
    const auto c = scenes::wall_force(wall, s.position_m, s.velocity_m_s);
    max_penetration = std::max(max_penetration, c.penetration_m);
    max_force = std::max(max_force, c.force_N.norm());
    if (c.penetration_m > 0) ++in_contact;
    // the emulator applies exactly what the driver commanded
    return c.force_N;
  });
  const FalconState& s = driver->state();
  EXPECT_EQ(s.phase, FalconPhase::active);
  EXPECT_EQ(s.fk_failures, 0u);
  EXPECT_GE(s.reports, 10000u);
  EXPECT_EQ(s.rejected_reports, 0u) << "the wall's contacts are within the arm's bounds";
  EXPECT_GT(in_contact, 1000) << "the scripted hand pushes into the wall every circle";
  // the hand pushes 20 mm past the wall with 250 N/m against 2000 N/m: ~2.2 mm, ~4.4 N
  EXPECT_GT(max_penetration, 0.0015);
  EXPECT_LT(max_penetration, 0.004);
  EXPECT_GT(max_force, 3.0);
  EXPECT_LT(max_force, 8.9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(emulator->motor_torque_Nm()[i], torque_from_command_Nm(s.commands.counts[i]));
  }
}

TEST_F(DriverTest, ForceIsRenderedAsCommandedTorques) {
  make();
  bring_up();
  run_ticks(50);
  const Vec3 f(1.0, -0.5, 2.0);
  run_ticks(1, [&](const FalconState&) { return f; });
  const FalconState& s = driver->state();
  const Vec3 tau = joint_torques_Nm(s.dx_dtheta, device_vector_to_mechanism(f));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.commands.counts[i], std::lround(-10000.0 * tau[i]));
  EXPECT_TRUE(s.force_N.isApprox(f));
}

TEST_F(DriverTest, UnplugMidRunZeroesForceAndReportsIt) {
  make();
  bring_up();
  run_ticks(500, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  ASSERT_NE(driver->state().commands.counts, (std::array<std::int16_t, 3>{}));
  emulator->faults().unplugged = true;
  run_ticks(5, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  const FalconState& s = driver->state();
  EXPECT_EQ(s.phase, FalconPhase::disconnected);
  EXPECT_FALSE(s.connected());
  EXPECT_FALSE(s.position_valid);
  EXPECT_EQ(s.force_N, Vec3::Zero());
  EXPECT_EQ(s.commands.counts, (std::array<std::int16_t, 3>{}));
}

TEST_F(DriverTest, SilenceZeroesTheForceFromTheSecondTickAndTheDriverResynchronisesWhenItAnswers) {
  make();
  bring_up();
  const auto push = [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); };
  run_ticks(200, push);
  emulator->faults().stalled = true;
  run_ticks(2, push);  // the reply already on its way, then one missed
  EXPECT_NE(driver->state().force_N, Vec3::Zero()) << "one late reply keeps the force";
  EXPECT_EQ(driver->state().faults, 0u);
  clock.advance(milliseconds(1));
  EXPECT_EQ(driver->read(clock.now()), DeviceStatus::error) << "the second silent read";
  EXPECT_EQ(driver->state().faults & kDeviceFaultSilent, kDeviceFaultSilent);
  driver->write(Vec3(2.0, 0.0, 0.0));
  EXPECT_EQ(driver->state().force_N, Vec3::Zero());
  EXPECT_EQ(driver->state().commands.counts, (std::array<std::int16_t, 3>{}));
  run_ticks(97, push);  // 100 ms of silence in all
  EXPECT_TRUE(driver->state().connected()) << "100 ms is far from the 500 ms timeout";
  EXPECT_FALSE(emulator->torque_enabled()) << "the device's own watchdog cut its motors";
  emulator->faults().stalled = false;
  clock.advance(milliseconds(1));
  driver->read(clock.now());
  driver->write(Vec3(2.0, 0.0, 0.0));  // the command that wakes it
  clock.advance(milliseconds(1));
  EXPECT_EQ(driver->read(clock.now()), DeviceStatus::ok);
  const FalconState& s = driver->state();
  EXPECT_EQ(s.faults, 0u);
  EXPECT_EQ(s.silences, 1u);
  EXPECT_EQ(s.resyncs, 1u);
  EXPECT_TRUE(s.position_valid);
  EXPECT_LT(s.velocity_m_s.norm(), 0.5) << "no velocity spike across the gap";
  driver->write(Vec3(2.0, 0.0, 0.0));
  EXPECT_NE(driver->state().force_N, Vec3::Zero()) << "forces again (the engine ramps them in)";
}

TEST_F(DriverTest, SilencePastTheTimeoutDisconnectsAfterAZeroPacket) {
  make();
  bring_up();
  const auto push = [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); };
  run_ticks(200, push);
  ASSERT_NE(emulator->motor_torque_Nm(), Vec3::Zero());
  // replies lost while the motors are driven: the device hears every command
  emulator->faults().reply_loss_probability = 1.0;
  run_ticks(4, push);
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero()) << "from the second silent tick the driver sends zero";
  run_ticks(494, push);
  EXPECT_TRUE(driver->state().connected());
  run_ticks(5, push);
  const FalconState& s = driver->state();
  EXPECT_EQ(s.phase, FalconPhase::disconnected);
  EXPECT_THAT(s.disconnect_reason, HasSubstr("stopped answering"));
  EXPECT_EQ(s.force_N, Vec3::Zero());
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero());
}

// after a stall the loop runs its late ticks back to back, faster than any
// reply comes: reads without a reply but within two periods are no silence
TEST_F(DriverTest, LateTicksRunBackToBackAreNoSilence) {
  make();
  bring_up();
  run_ticks(100, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
  for (int k = 0; k < 4; ++k) {  // four reads 0.2 ms apart: the replies take 0.5 ms
    clock.advance(std::chrono::microseconds(200));
    EXPECT_EQ(driver->read(clock.now()), DeviceStatus::ok) << k;
    driver->write(Vec3(1.0, 0.0, 0.0));
  }
  EXPECT_EQ(driver->state().silences, 0u);
  EXPECT_NE(driver->state().force_N, Vec3::Zero());
}

TEST_F(DriverTest, TheTimeoutIsConfigurable) {
  make();
  FalconDriverOptions o;
  o.silence.timeout = milliseconds(50);
  driver = std::make_unique<FalconDriver>(model, *emulator, o);
  bring_up();
  run_ticks(100);
  emulator->faults().stalled = true;
  run_ticks(45);
  EXPECT_TRUE(driver->state().connected());
  run_ticks(10);
  EXPECT_FALSE(driver->state().connected());
}

TEST_F(DriverTest, RepliesLostNowAndThenWhileDrivenCostATickOfForceAndNothingElse) {
  make();
  bring_up();
  emulator->faults().reply_loss_probability = 0.2;
  int rendered = 0;
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    run_ticks(1, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
    if (driver->state().force_N != Vec3::Zero()) ++rendered;
    worst = std::max(worst, (driver->state().position_mech_m - emulator->mechanism().position_mech_m()).norm());
  }
  const FalconState& s = driver->state();
  EXPECT_TRUE(s.connected());
  EXPECT_GT(s.silences, 50u) << "two lost in a row, 4 % of ticks";
  EXPECT_EQ(s.silences, s.resyncs + (s.faults & kDeviceFaultSilent ? 1u : 0u));
  EXPECT_GT(rendered, 4500) << "a lone lost reply keeps the force";
  EXPECT_LT(worst, 2e-3) << "a held pose is at most a few ticks old";
}

TEST_F(DriverTest, PowerLossMidRunEndsTheRunWithAReasonAndTheMotorsOff) {
  make();
  bring_up();
  run_ticks(200, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  emulator->faults().powered_off = true;
  run_ticks(50, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  EXPECT_FALSE(emulator->torque_enabled());
  emulator->faults().powered_off = false;  // power returns: the bootloader runs, the firmware is gone
  run_ticks(500, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  const FalconState& s = driver->state();
  EXPECT_FALSE(emulator->firmware_running());
  EXPECT_EQ(s.phase, FalconPhase::disconnected);
  EXPECT_THAT(s.disconnect_reason, HasSubstr("firmware was reset"));
  EXPECT_FALSE(emulator->torque_enabled());
}

TEST_F(DriverTest, FlippedBitsOnTheWireAreHeldInsteadOfRendered) {
  struct Outcome {
    double worst_error_m = 0.0, worst_force_step_N = 0.0;
    std::uint64_t rejected = 0;
    std::uint32_t faults = 0;
  };
  // 20 s against the wall with one flipped bit per 1000 report bytes (ten
  // times the rate that let 53 mm jumps through before the check)
  const auto run = [&](const FalconDriverOptions& options) {
    driver.reset();  // before the emulator it talks to
    make();
    driver = std::make_unique<FalconDriver>(model, *emulator, options);
    bring_up();
    emulator->faults().bit_flip_probability = 1e-3;
    scenes::VirtualWallParams wall;
    Outcome o;
    Vec3 last_force = Vec3::Zero();
    for (int k = 0; k < 20000; ++k) {
      run_ticks(1, [&](const FalconState& st) {
        return st.position_valid ? scenes::wall_force(wall, st.position_m, st.velocity_m_s).force_N
                                 : Vec3(Vec3::Zero());
      });
      const FalconState& st = driver->state();
      o.worst_error_m = std::max(o.worst_error_m, (st.position_mech_m - emulator->mechanism().position_mech_m()).norm());
      o.worst_force_step_N = std::max(o.worst_force_step_N, (st.force_N - last_force).norm());
      last_force = st.force_N;
    }
    o.rejected = driver->state().rejected_reports;
    o.faults = driver->state().faults;
    EXPECT_TRUE(driver->state().connected());
    return o;
  };
  const Outcome checked = run(FalconDriverOptions{});
  EXPECT_GT(checked.rejected, 20u);
  EXPECT_EQ(checked.faults & kDeviceFaultEncoderLatched, 0u);
  // a clean run's largest step is 0.75 N (the wall's contacts), its error 0.23 mm
  EXPECT_LT(checked.worst_error_m, 1e-3) << "a flip small enough to pass moves the pose by 0.5 mm at most";
  EXPECT_LT(checked.worst_force_step_N, 1.5);

  // what the driver did before: every count taken (only a flipped homed bit is still held)
  FalconDriverOptions unchecked;
  unchecked.arm_top_speed_rad_s = 1e12;
  unchecked.arm_top_acceleration_rad_s2 = 1e18;
  const Outcome before = run(unchecked);
  EXPECT_LT(before.rejected, checked.rejected / 4);
  EXPECT_GT(before.worst_error_m, 10e-3) << "the same wire without the check";
  EXPECT_GT(before.worst_force_step_N, 5.0);
}

// The Falcon answers each command with its encoders as the command arrives:
// after the loop stalls, the first report read was sampled before the stall,
// and the next one 10 ms after it. Timed by when they are read, the first
// looks like a grip that stopped and the second like a jump: a report held
// as implausible and a velocity several times the hand's. Timed by the
// command they answer, the velocity follows the hand through the stall.
TEST_F(DriverTest, AReportAfterAStallIsTimedByTheCommandItAnswers) {
  make();
  bring_up();
  run_ticks(500);
  const auto speed_error = [&] {
    return std::abs(driver->state().velocity_m_s.norm() - emulator->mechanism().velocity_mech_m_s().norm());
  };
  double worst_before = 0.0;
  for (int k = 0; k < 500; ++k) {
    run_ticks(1);
    worst_before = std::max(worst_before, speed_error());
  }
  double worst_after = 0.0, speed = 0.0;
  for (int stall = 0; stall < 10; ++stall) {
    clock.advance(milliseconds(10));  // the loop sends and reads nothing
    for (int k = 0; k < 100; ++k) {
      run_ticks(1);
      worst_after = std::max(worst_after, speed_error());
      speed = std::max(speed, emulator->mechanism().velocity_mech_m_s().norm());
    }
  }
  EXPECT_EQ(driver->state().rejected_reports, 0u);
  ASSERT_GT(speed, 0.05) << "the hand moves the grip";
  EXPECT_LT(worst_after, 2.0 * worst_before + 0.01)
      << "the velocity's error through ten 10 ms stalls, against " << worst_before << " m/s without";
}

TEST_F(DriverTest, AFrozenCounterThatCatchesUpIsHeldAFewTicksThenTaken) {
  make();
  bring_up();
  run_ticks(300);
  emulator->faults().frozen_axis = 1;  // the hand keeps moving the grip: the count falls behind
  run_ticks(400);
  EXPECT_EQ(driver->state().faults, 0u) << "a still counter is plausible: the driver cannot tell";
  ASSERT_GT((driver->state().position_mech_m - emulator->mechanism().position_mech_m()).norm(), 5e-3);
  emulator->faults().frozen_axis = -1;  // it jumps to the arm's true angle, hundreds of counts away
  int held = 0;
  for (int k = 0; k < 20; ++k) {
    run_ticks(1);
    if (driver->state().faults & kDeviceFaultEncoderStep) ++held;
  }
  const FalconState& s = driver->state();
  EXPECT_GT(held, 0) << "the jump is implausible at first";
  EXPECT_LT(held, 10) << "and taken once the speed bound has grown past it";
  EXPECT_EQ(s.faults, 0u);
  EXPECT_TRUE(s.position_valid);
  EXPECT_LT((s.position_mech_m - emulator->mechanism().position_mech_m()).norm(), 1e-3);
}

TEST_F(DriverTest, ALatchedEncoderFaultHoldsZeroUntilCleared) {
  make();
  bring_up();
  run_ticks(100);
  emulator->faults().encoder_offset = {32000, 0, 0};  // a counter that wrapped
  run_ticks(20, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
  ASSERT_TRUE(driver->state().faults & kDeviceFaultEncoderLatched);
  EXPECT_GE(driver->state().rejected_reports, 10u);
  EXPECT_FALSE(driver->state().position_valid);
  emulator->faults().encoder_offset = {};
  run_ticks(20, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
  EXPECT_TRUE(driver->state().faults & kDeviceFaultEncoderLatched) << "latched: good reports do not clear it";
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero());
  driver->clear_faults();
  run_ticks(5, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
  EXPECT_EQ(driver->state().faults, 0u);
  EXPECT_TRUE(driver->state().position_valid);
  EXPECT_NE(emulator->motor_torque_Nm(), Vec3::Zero());
}

TEST_F(DriverTest, ACounterThatWrapsIsLatchedAsAnEncoderFaultWithinTenTicks) {
  make();
  bring_up();
  run_ticks(100);
  emulator->faults().encoder_offset = {32000, 0, 0};  // the count leaves the arm's travel and wraps at 16 bits
  int forced = 0;
  for (int k = 0; k < 2000; ++k) {
    run_ticks(1, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
    if (emulator->motor_torque_Nm() != Vec3::Zero() && k > 12) ++forced;
  }
  EXPECT_EQ(forced, 0) << "held for ten ticks, then zero";
  EXPECT_TRUE(driver->state().faults & kDeviceFaultEncoderLatched);
  EXPECT_TRUE(driver->state().connected());
}

TEST_F(DriverTest, AnAxisThatNeverHomesIsNamed) {
  EmulatorOptions o;
  make(homing_stroke_then(exploring_circle()), o);
  emulator->faults().never_homes_axis = 1;
  ASSERT_TRUE(driver->load_firmware(image()));
  HomingOptions h;
  h.timeout = std::chrono::seconds(4);
  const Status s = driver->home(clock, h);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("axis 2 never reported homed"));
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero());
}

TEST_F(DriverTest, AFailedWriteIsCountedAndTheNextOnesGoThrough) {
  make();
  bring_up();
  run_ticks(100, [](const FalconState&) { return Vec3(1.0, 0.0, 0.0); });
  emulator->faults().failing_writes = 3;
  std::vector<DeviceStatus> statuses;
  for (int k = 0; k < 6; ++k) {
    clock.advance(milliseconds(1));
    driver->read(clock.now());
    statuses.push_back(driver->write(Vec3(1.0, 0.0, 0.0)));
  }
  EXPECT_EQ(statuses[0], DeviceStatus::error);
  EXPECT_EQ(statuses[2], DeviceStatus::error);
  EXPECT_EQ(statuses[5], DeviceStatus::ok);
  EXPECT_EQ(driver->state().transport_errors, 3u);
  EXPECT_TRUE(driver->state().connected());
  EXPECT_NE(emulator->motor_torque_Nm(), Vec3::Zero()) << "forces again once the writes go through";
}

TEST_F(DriverTest, ASlowReplyIsLateButNeverSilent) {
  EmulatorOptions o;
  o.reply_latency = std::chrono::microseconds(1500);  // later than one tick
  make(homing_stroke_then(exploring_circle()), o);
  bring_up();
  run_ticks(10);
  const std::uint64_t silences = driver->state().silences;
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    run_ticks(1, [](const FalconState&) { return Vec3(0.5, 0.0, 0.0); });
    worst = std::max(worst, (driver->state().position_mech_m - emulator->mechanism().position_mech_m()).norm());
  }
  EXPECT_TRUE(driver->state().connected());
  EXPECT_EQ(driver->state().silences, silences) << "one reply each tick, each 1.5 ms old";
  EXPECT_NE(driver->state().force_N, Vec3::Zero());
  EXPECT_LT(worst, 2e-3) << "two ticks of lag at the circle's speed";
}

TEST_F(DriverTest, EmulatorDropsTorqueWhenNotPolled) {
  make();
  bring_up();
  run_ticks(100, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  EXPECT_TRUE(emulator->torque_enabled());
  clock.advance(milliseconds(2));
  (void)emulator->read(std::span<std::uint8_t>(), std::chrono::microseconds(0));
  EXPECT_TRUE(emulator->torque_enabled());
  clock.advance(milliseconds(2));
  (void)emulator->read(std::span<std::uint8_t>(), std::chrono::microseconds(0));
  EXPECT_FALSE(emulator->torque_enabled()) << "3 ms watchdog";
}

TEST_F(DriverTest, GarbageOnTheWireIsSkipped) {
  make();
  bring_up();
  emulator->faults().garbage_probability = 0.3;
  run_ticks(3000);
  const FalconState& s = driver->state();
  EXPECT_TRUE(s.connected());
  EXPECT_GT(s.discarded_bytes, 100u);
  EXPECT_EQ(s.fk_failures, 0u);
  EXPECT_LT((s.position_mech_m - emulator->mechanism().position_mech_m()).norm(), 1e-3);
}

TEST_F(DriverTest, ShortReadsAreReassembled) {
  make();
  bring_up();
  emulator->faults().short_read_max = 5;
  run_ticks(2000);
  const FalconState& s = driver->state();
  EXPECT_TRUE(s.connected());
  EXPECT_TRUE(s.position_valid);
  EXPECT_LT((s.position_mech_m - emulator->mechanism().position_mech_m()).norm(), 1e-3);
}

TEST_F(DriverTest, ButtonsArriveInTheState) {
  make();
  bring_up();
  emulator->set_buttons(0b0101);
  run_ticks(3);
  EXPECT_EQ(driver->state().buttons, 0b0101);
  emulator->set_buttons(0);
  run_ticks(3);
  EXPECT_EQ(driver->state().buttons, 0);
}

TEST_F(DriverTest, DeactivateSendsZero) {
  make();
  bring_up();
  run_ticks(100, [](const FalconState&) { return Vec3(3.0, 0.0, 0.0); });
  driver->deactivate();
  EXPECT_EQ(driver->state().phase, FalconPhase::homed);
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero());
  run_ticks(10, [](const FalconState&) { return Vec3(3.0, 0.0, 0.0); });
  EXPECT_EQ(emulator->motor_torque_Nm(), Vec3::Zero()) << "inactive: no force whatever is asked";
}

TEST_F(DriverTest, RunsOnTheHapticLoopForTenSimulatedSeconds) {
  make();
  bring_up();
  engine::HapticLoop loop(clock, engine::LoopOptions{1000.0});
  const auto ticks = loop.run(std::chrono::seconds(10), [&](const engine::HapticLoop::TickInfo& t) {
    driver->read(t.now);
    driver->write(Vec3::Zero());
    return driver->state().connected();
  });
  EXPECT_EQ(ticks, 10000u);
  EXPECT_EQ(driver->state().fk_failures, 0u);
  // the hand's target and the measured grip agree to a few mm (the hand is a soft spring)
  const Vec3 target = hand->target_m(clock.now());
  EXPECT_LT((driver->state().position_m - target).norm(), 0.01);
}

}  // namespace
}  // namespace falconry::devices
