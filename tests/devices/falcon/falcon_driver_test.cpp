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

TEST_F(DriverTest, ADeviceThatStopsAnsweringIsDisconnectedAndLosesTorque) {
  make();
  bring_up();
  run_ticks(200, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  emulator->faults().stalled = true;
  run_ticks(9, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  EXPECT_TRUE(driver->state().connected()) << "9 ms of silence is tolerated";
  run_ticks(3, [](const FalconState&) { return Vec3(2.0, 0.0, 0.0); });
  EXPECT_EQ(driver->state().phase, FalconPhase::disconnected);
  EXPECT_EQ(driver->state().force_N, Vec3::Zero());
  EXPECT_FALSE(emulator->torque_enabled()) << "the device side dropped torque too";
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
