#include "devices/wrist/wrist_driver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices/wrist/wrist_emulator.hpp"
#include "core/clock.hpp"

namespace falconry::devices {
namespace {

using ::testing::HasSubstr;
using std::chrono::milliseconds;

class WristTest : public ::testing::Test {
 protected:
  WristParams params;
  SimulatedClock clock;
  WristEmulator emulator{params, clock};
  WristDriver driver{params, emulator};

  void bring_up() {
    const Status s = driver.configure();
    ASSERT_TRUE(s) << s.message();
    ASSERT_TRUE(driver.activate());
  }
  void run(int ticks, const Vec3& torque) {
    for (int k = 0; k < ticks; ++k) {
      clock.advance(milliseconds(1));
      driver.read(clock.now());
      driver.write(torque);
    }
  }
};

TEST_F(WristTest, HelloReportsTheController) {
  ASSERT_TRUE(driver.configure());
  EXPECT_EQ(driver.state().phase, WristPhase::configured);
  EXPECT_EQ(driver.state().controller.counts_per_motor_rev, 2048u);
  EXPECT_EQ(driver.state().controller.max_current_mA, 1500);
}

TEST_F(WristTest, ConfigurationThatDisagreesWithTheControllerIsRefused) {
  WristParams wrong = params;
  wrong.counts_per_motor_rev = 1024;
  WristDriver d(wrong, emulator);
  const Status s = d.configure();
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("counts 2048 per motor turn"));
  WristParams greedy = params;
  greedy.max_current_A = 3.0;
  const Status g = WristDriver(greedy, emulator).configure();
  ASSERT_FALSE(g);
  EXPECT_THAT(g.message(), HasSubstr("at most 1500 mA"));
}

TEST_F(WristTest, ASilentControllerIsReported) {
  emulator.faults().stalled = true;
  const Status s = driver.configure();
  ASSERT_FALSE(s);
  EXPECT_THAT(s.message(), HasSubstr("did not answer the hello"));
}

TEST_F(WristTest, TorqueTurnsTheJointsTheRightWay) {
  bring_up();
  run(50, Vec3(0.02, -0.02, 0.0));  // short of the joint stops
  const WristState& s = driver.state();
  EXPECT_GT(emulator.q_rad()[0], 0.2);
  EXPECT_LT(emulator.q_rad()[1], -0.2);
  EXPECT_NEAR(emulator.q_rad()[2], 0.0, 1e-9);
  // the driver reads the joints back through the encoders: a count, plus the
  // motion since the state was sent (under a tick)
  const double rad_per_count = 2 * M_PI / (params.counts_per_motor_rev * params.gear_ratio);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.q_rad[i], emulator.q_rad()[i], rad_per_count + 1.0e-3 * std::abs(emulator.qd_rad_s()[i]));
  }
  const double Nm_per_A = params.gear_ratio * params.gear_efficiency * params.torque_constant_Nm_A;
  EXPECT_NEAR(emulator.current_A()[0], 0.02 / Nm_per_A, 1e-3);
  EXPECT_EQ(s.faults & kWristFaultDisabled, 0);
  EXPECT_EQ(s.commands_lost, 0u);
  EXPECT_EQ(s.states_lost, 0u);
}

TEST_F(WristTest, TheDeviceWatchdogCutsCurrentWhenCommandsStopAndTheDriverClearsItWhenTheyResume) {
  bring_up();
  run(50, Vec3(0.05, 0.05, 0.05));
  ASSERT_TRUE(emulator.enabled());
  clock.advance(milliseconds(4));
  (void)emulator.read(std::span<std::uint8_t>(), std::chrono::microseconds(0));
  EXPECT_TRUE(emulator.enabled()) << "5 ms watchdog";
  clock.advance(milliseconds(3));
  (void)emulator.read(std::span<std::uint8_t>(), std::chrono::microseconds(0));
  EXPECT_FALSE(emulator.enabled());
  EXPECT_EQ(emulator.current_A(), Vec3::Zero());
  EXPECT_TRUE(emulator.fault_bits() & kWristFaultWatchdog);
  // the driver sees the latched fault in the next state, and asks for it to
  // be cleared with the next command: commands flow again
  run(1, Vec3::Zero());
  run(1, Vec3::Zero());
  EXPECT_TRUE(driver.state().faults & kWristFaultWatchdog);
  EXPECT_TRUE(driver.state().device_faults & kDeviceFaultWristWatchdog);
  EXPECT_EQ(driver.state().watchdog_clears, 1u);
  run(3, Vec3(0.05, 0, 0));
  EXPECT_FALSE(driver.state().faults & kWristFaultWatchdog);
  EXPECT_TRUE(emulator.enabled());
  EXPECT_GT(emulator.current_A()[0], 0.0);
}

TEST_F(WristTest, CrcErrorsAreCountedAndSurvived) {
  bring_up();
  emulator.faults().corrupt_probability = 0.2;
  run(1000, Vec3(0.01, 0, 0));
  const WristState& s = driver.state();
  EXPECT_TRUE(s.connected());
  EXPECT_GT(s.crc_errors, 100u);
  EXPECT_LT(s.crc_errors, 300u);
  EXPECT_GT(s.states, 700u);
  EXPECT_GT(s.states_lost, 0u) << "a corrupt state is a lost state";
}

TEST_F(WristTest, LostPacketsBothWaysAreCounted) {
  bring_up();
  emulator.faults().drop_command_probability = 0.05;
  emulator.faults().drop_state_probability = 0.05;
  run(2000, Vec3(0.01, 0, 0));
  const WristState& s = driver.state();
  EXPECT_TRUE(s.connected());
  EXPECT_GT(s.commands_lost, 40u);
  EXPECT_LT(s.commands_lost, 200u);
  EXPECT_GT(s.states_lost, 40u);
}

TEST_F(WristTest, OvercurrentLatchesUntilCleared) {
  bring_up();
  run(5, Vec3(0.02, 0, 0));
  emulator.faults().overcurrent = true;
  run(5, Vec3(0.02, 0, 0));
  EXPECT_TRUE(driver.state().faults & kWristFaultOvercurrent);
  EXPECT_EQ(emulator.current_A(), Vec3::Zero());
  driver.clear_faults();
  run(3, Vec3(0.02, 0, 0));
  EXPECT_FALSE(driver.state().faults & kWristFaultOvercurrent);
  EXPECT_GT(emulator.current_A()[0], 0.0);
}

TEST_F(WristTest, UnplugAndStallAreDisconnectsWithZeroOutput) {
  bring_up();
  run(10, Vec3(0.05, 0, 0));
  emulator.faults().unplugged = true;
  run(2, Vec3(0.05, 0, 0));
  EXPECT_EQ(driver.state().phase, WristPhase::disconnected);
  EXPECT_EQ(driver.state().current_A, Vec3::Zero());

  SimulatedClock c2;
  WristEmulator e2(params, c2);
  WristDriver d2(params, e2);
  ASSERT_TRUE(d2.configure());
  ASSERT_TRUE(d2.activate());
  e2.faults().stalled = true;
  // nothing heard since activation: the silence counts from the first read,
  // and is one when two periods have passed since it
  for (int k = 0; k < 3; ++k) {
    c2.advance(milliseconds(1));
    d2.read(c2.now());
    d2.write(Vec3(0.05, 0, 0));
  }
  EXPECT_TRUE(d2.state().device_faults & kDeviceFaultSilent);
  EXPECT_EQ(d2.state().current_A, Vec3::Zero());
  for (int k = 0; k < 500; ++k) {
    c2.advance(milliseconds(1));
    d2.read(c2.now());
    d2.write(Vec3(0.05, 0, 0));
  }
  EXPECT_EQ(d2.state().phase, WristPhase::disconnected) << "past the 500 ms timeout";
  EXPECT_EQ(e2.current_A(), Vec3::Zero());
}

TEST_F(WristTest, ASilenceShorterThanTheTimeoutRecoversWithoutTheUser) {
  bring_up();
  run(20, Vec3(0.05, 0, 0));
  emulator.faults().stalled = true;
  run(50, Vec3(0.05, 0, 0));  // the controller's watchdog trips
  EXPECT_TRUE(driver.state().connected());
  EXPECT_EQ(emulator.current_A(), Vec3::Zero());
  emulator.faults().stalled = false;
  run(5, Vec3(0.05, 0, 0));
  const WristState& s = driver.state();
  EXPECT_EQ(s.silences, 1u);
  EXPECT_EQ(s.watchdog_clears, 1u);
  EXPECT_EQ(s.device_faults, 0u);
  EXPECT_GT(emulator.current_A()[0], 0.0);
}

// a controller that answers 1.5 ms late, longer than a period, is late but
// never silent: every tick from the second on has a state, the current follows
TEST(WristSlowReply, ALateStateIsNeverASilence) {
  WristParams params;
  SimulatedClock clock;
  WristEmulatorOptions options;
  options.reply_latency = std::chrono::microseconds(1500);
  WristEmulator emulator(params, clock, options);
  WristDriver driver(params, emulator);
  ASSERT_TRUE(driver.configure());
  ASSERT_TRUE(driver.activate());
  for (int k = 0; k < 2000; ++k) {
    clock.advance(milliseconds(1));
    driver.read(clock.now());
    driver.write(Vec3(0.05, 0, 0));
  }
  const WristState& s = driver.state();
  EXPECT_EQ(s.silences, 0u);
  EXPECT_EQ(s.device_faults, 0u);
  EXPECT_TRUE(s.connected());
  EXPECT_GT(emulator.current_A()[0], 0.0) << "the torque reaches the motor";
}

TEST_F(WristTest, SaturatedTorqueKeepsItsDirection) {
  bring_up();
  run(1, Vec3(1.0, -0.5, 0.0));
  const WristState& s = driver.state();
  EXPECT_TRUE(s.saturated);
  EXPECT_NEAR(s.current_A[0], params.max_current_A, 1e-12);
  EXPECT_NEAR(s.current_A[1], -0.5 * params.max_current_A, 1e-12);
}

}  // namespace
}  // namespace falconry::devices
