// One Novint Falcon: a non-real-time lifecycle (firmware, homing, activation)
// and a real-time read()/write() pair called once per haptic tick, after the
// ros2_control split. The transport is opened by the caller (the USB transport
// or the emulator), so every path here runs against both.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "core/clock.hpp"
#include "devices/falcon/falcon_firmware.hpp"
#include "devices/falcon/falcon_kinematics.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/falcon/falcon_protocol.hpp"
#include "devices/haptic_device.hpp"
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
  Nanos reply_timeout{std::chrono::milliseconds(10)};  // silence longer than this: disconnected
  double velocity_cutoff_hz = 100.0;                    // first-order filter on the differenced velocity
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

  const FalconState& state() const { return state_; }
  const FalconModel& model() const { return model_; }

 private:
  DeviceStatus send(const FalconCommand& command);
  void mark_disconnected();
  void update_pose(Nanos now);

  const FalconModel& model_;
  FalconTransport& transport_;
  FalconDriverOptions options_;
  FalconState state_;
  FalconFrameParser parser_;
  FalconFkState fk_state_;
  std::optional<Nanos> last_heard_;  // last report, or the first read after a pause
  Nanos last_pose_time_{0};
  bool have_last_pose_ = false;
  bool homing_ = false;
};

}  // namespace falconry::devices
