// One Novint Falcon: a non-real-time lifecycle (firmware, homing, activation)
// and a real-time read()/write() pair called once per haptic tick, after the
// ros2_control split. The transport is opened by the caller (the USB transport
// or the emulator), so every path here runs against both.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <span>

#include "core/clock.hpp"
#include "devices/falcon/falcon_firmware.hpp"
#include "devices/falcon/falcon_kinematics.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/falcon/falcon_protocol.hpp"
#include "devices/haptic_device.hpp"
#include "devices/reply_watch.hpp"
#include "devices/transport/byte_stream.hpp"

namespace falconry::devices {

enum class FalconPhase : std::uint8_t {
  opened,          // transport open, firmware not known to run
  firmware_ready,  // firmware answers runtime packets
  homed,           // encoders are referenced; positions are valid
  active,          // forces are sent
  disconnected,    // the device stopped answering or vanished; output is zero
};

const char* to_string(FalconPhase phase);

struct FalconDriverOptions {
  SilencePolicy silence{};
  double velocity_cutoff_hz = 100.0;  // first-order filter on the differenced velocity
  // What a motor arm can do, to judge a report by: the frame has no checksum,
  // so a flipped bit shows as an encoder jump. Chosen, not measured:
  //  - top speed 100 rad/s (6 m/s at the end of the 60 mm arm, beyond what a
  //    hand flinging the grip reaches);
  //  - top acceleration 5e3 rad/s^2 (300 m/s^2 at the end of the arm: an
  //    arm at 1.5 m/s stopped within 5 ms).
  // A report is implausible when a count moved more than the top speed allows
  // since the last accepted report, or strays from the constant-velocity
  // prediction by more than half the top acceleration times dt^2, plus the
  // rate times dt (the newest report may answer the command before the one
  // it is timed by: the reply takes about half a millisecond, longer than a
  // period at 4 kHz), plus the rate's own quantisation (2 counts over the at
  // least 0.5 ms it is taken over), plus 3 counts: 9 counts at rest at 1 kHz,
  // so a flipped bit worth 16 counts or more (0.7 mm at the grip) is caught at
  // rest; smaller ones, and larger ones while the grip moves fast, pass. It is
  // held instead of used, and the next report is judged by the speed alone.
  // The bound grows with the time since the last accepted report, so a true
  // jump (a counter that froze and caught up) is taken after a few held
  // ticks; one that stays implausible for implausible_in_row_to_fault reports
  // (a wrapped counter) latches a fault.
  double arm_top_speed_rad_s = 100.0;
  double arm_top_acceleration_rad_s2 = 5.0e3;
  // implausible reports in a row (steps, or an axis unhomed while running)
  // before the driver latches a fault and the force stays zero
  int implausible_in_row_to_fault = 10;
  FkOptions fk{};
};

struct HomingOptions {
  Nanos timeout{std::chrono::seconds(60)};
  Nanos period{std::chrono::milliseconds(1)};
  Nanos progress_interval{std::chrono::milliseconds(100)};
};

struct HomingProgress {
  std::array<bool, 3> homed{};
  Nanos elapsed{0};
};

// Everything the driver knows after the last read()/write(); read by the tick.
struct FalconState {
  FalconPhase phase = FalconPhase::opened;

  // last report
  std::array<std::int16_t, 3> encoder{};
  std::uint8_t buttons = 0;
  std::array<bool, 3> homed{};
  Nanos last_report_time{0};

  // pose, valid when position_valid
  Vec3 theta_rad = Vec3::Zero();
  Vec3 position_mech_m = Vec3::Zero();
  Vec3 position_m = Vec3::Zero();    // device frame
  Vec3 velocity_m_s = Vec3::Zero();  // device frame, filtered
  Mat3 dx_dtheta = Mat3::Zero();     // forward Jacobian, mechanism frame
  bool position_valid = false;

  // last output
  Vec3 force_N = Vec3::Zero();    // device frame, as rendered after saturation
  Vec3 torque_Nm = Vec3::Zero();  // joint torques, as rendered after saturation
  MotorCommands commands{};
  std::uint8_t leds = 0;

  // counters (faults are counted, never thrown)
  std::uint64_t reports = 0;
  std::uint64_t fk_failures = 0;
  std::uint64_t saturated_ticks = 0;
  std::uint64_t transport_errors = 0;
  std::uint64_t discarded_bytes = 0;
  std::uint64_t rejected_reports = 0;  // implausible: held, not used
  std::uint64_t silences = 0;          // times it missed enough replies for zero force
  std::uint64_t resyncs = 0;           // times replies came back after one

  std::uint32_t faults = 0;  // kDeviceFault* bits of the last read
  const char* disconnect_reason = "";

  bool connected() const { return phase != FalconPhase::disconnected; }
};

class FalconDriver {
 public:
  FalconDriver(const FalconModel& model, FalconTransport& transport, FalconDriverOptions options = {});
  // Sends a last zero-force packet.
  ~FalconDriver();
  FalconDriver(const FalconDriver&) = delete;
  FalconDriver& operator=(const FalconDriver&) = delete;

  // --- lifecycle, not real-time ---
  // Downloads the image unless firmware already runs (or `always` is set).
  Status load_firmware(std::span<const std::uint8_t> image, const HandshakeOptions& options = {},
                       bool always = false);
  // Polls in homing mode until all three axes report homed. LEDs: red while
  // no axis is homed, blue while some are, green when done.
  Status home(Clock& clock, const HomingOptions& options = {},
              const std::function<void(const HomingProgress&)>& progress = {});
  Status activate();
  void deactivate();  // zero force from now on; stays homed
  // makes a home() running on another thread return within a period
  void cancel_start() { cancel_.store(true, std::memory_order_release); }

  // --- real-time: once per tick, read() then write() ---
  DeviceStatus read(Nanos now);
  // Renders a device-frame force at the grip: J^T F to joint torques, to
  // motor commands (saturated together). Zero unless active and the pose is valid.
  DeviceStatus write(const Vec3& force_N);
  // Sends commands computed elsewhere (a composite device's mapping, which
  // saturates its Falcons together): `torque_Nm` the joint torques they
  // render, `force_N` the device-frame force. Zero unless active and the pose is valid.
  DeviceStatus write(const MotorCommands& commands, const Vec3& torque_Nm, const Vec3& force_N);
  void set_leds(std::uint8_t leds) { state_.leds = leds; }
  // clears a latched encoder fault: the next report is taken as it is (homing
  // lost stays: the Falcon must be homed again)
  void clear_faults();

  const FalconState& state() const { return state_; }
  const FalconModel& model() const { return model_; }

 private:
  DeviceStatus send(const FalconCommand& command);
  void mark_disconnected(const char* reason);
  // `rate`: the step from the last accepted report is a velocity to predict by
  void take_report(const FalconReport& report, Nanos sampled, bool rate);
  bool plausible(const FalconReport& report, Nanos sampled) const;
  // the most counts an encoder can move in `dt`, and the most it can stray
  // from the constant-velocity prediction
  double max_encoder_step(Nanos dt) const;
  double max_encoder_surprise(Nanos dt, double rate_counts_s) const;
  void update_pose(Nanos sampled);
  bool rendering() const;

  const FalconModel& model_;
  FalconTransport& transport_;
  FalconDriverOptions options_;
  FalconState state_;
  FalconFrameParser parser_;
  FalconFkState fk_state_;
  ReplyWatch watch_;
  // the last report taken for the pose, to judge the next one by
  bool have_last_encoder_ = false;
  bool have_encoder_rate_ = false;
  Nanos last_encoder_time_{0};
  std::array<double, 3> encoder_rate_{};  // counts per second over rate_interval_s_, to the last accepted
  double rate_interval_s_ = 1e-3;
  // the accepted report the next rate is taken from (at least kMinRateInterval before it)
  bool have_rate_anchor_ = false;
  Nanos rate_anchor_time_{0};
  std::array<std::int16_t, 3> rate_anchor_encoder_{};
  int implausible_in_row_ = 0;
  std::uint32_t latched_ = 0;  // kDeviceFaultEncoderLatched, kDeviceFaultHomingLost
  Nanos last_pose_time_{0};
  bool have_last_pose_ = false;
  bool homing_ = false;
  bool stale_reports_ = false;  // activated: the next read's reports are from before the loop
  // When a report's encoders were sampled. The Falcon answers each command
  // with one report of its encoders as the command arrives, so the newest
  // report read answers the last command sent, and was sampled about then,
  // not when it is read: after the loop stalls, the first report read is as
  // old as the stall. Poses and rates are timed by the command they answer.
  Nanos last_read_time_{0};
  Nanos last_command_time_{0};
  bool command_sent_ = false;
  std::atomic<bool> cancel_{false};
};

}  // namespace falconry::devices
