// The wrist motor controller, host side: the same split as the Falcon's
// driver, a non-real-time lifecycle (open the pipe, configure with a hello,
// activate) and a real-time read()/write() pair per tick.
#pragma once

#include <cstdint>
#include <optional>

#include "core/clock.hpp"
#include "devices/transport/byte_stream.hpp"
#include "devices/wrist/wrist_kinematics.hpp"
#include "core/status.hpp"
#include "devices/haptic_device.hpp"
#include "devices/reply_watch.hpp"
#include "devices/wrist/wrist_protocol.hpp"

namespace falconry::devices {

enum class WristPhase : std::uint8_t { opened, configured, active, disconnected };

const char* to_string(WristPhase phase);

struct WristDriverOptions {
  std::uint16_t watchdog_ms = 5;  // the device cuts current after this silence
  SilencePolicy silence{};
  std::chrono::microseconds hello_timeout{std::chrono::milliseconds(100)};
  int hello_attempts = 3;
};

struct WristState {
  WristPhase phase = WristPhase::opened;
  Vec3 q_rad = Vec3::Zero();
  // a state has given q_rad since the wrist was activated (before, q_rad is
  // not the joints': a pose made of it is no pose)
  bool joints_valid = false;
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 measured_current_A = Vec3::Zero();
  std::uint16_t faults = 0;  // the device's fault bits of the last state
  std::uint32_t device_faults = 0;  // kDeviceFault* bits of the last read
  Vec3 torque_Nm = Vec3::Zero();  // joint torques sent, after saturation
  Vec3 current_A = Vec3::Zero();  // currents sent
  bool saturated = false;
  WristHelloReply controller{};

  std::uint64_t states = 0;
  std::uint64_t states_lost = 0;    // gaps in the device's sequence numbers
  std::uint64_t commands_lost = 0;  // commands the device never acknowledged
  std::uint64_t crc_errors = 0;
  std::uint64_t transport_errors = 0;
  std::uint64_t silences = 0;         // times it missed enough states for zero current
  std::uint64_t watchdog_clears = 0;  // watchdog trips cleared when the states resumed

  bool connected() const { return phase != WristPhase::disconnected; }
};

class WristDriver {
 public:
  WristDriver(const WristParams& params, ByteStream& stream, WristDriverOptions options = {});
  ~WristDriver();  // sends a last disabled command
  WristDriver(const WristDriver&) = delete;
  WristDriver& operator=(const WristDriver&) = delete;

  // hello -> hello reply: checks the protocol version and that the
  // controller's encoder and current figures agree with the configuration
  Status configure();
  Status activate();
  void deactivate();
  void clear_faults() { clear_requested_ = true; }

  // --- real-time ---
  // error: a transfer failed, the controller is silent (2 reads), or it
  // reports a latched fault (watchdog, overcurrent, encoder: its outputs are
  // off until cleared). A watchdog trip is cleared by the driver as soon as
  // states arrive again: it means only that commands stopped for a while.
  DeviceStatus read(Nanos now);
  // joint torques through the motors' constants to currents (saturated together)
  DeviceStatus write(const Vec3& joint_torque_Nm);
  // currents computed elsewhere (the Falcon + wrist mapping); zero unless active
  DeviceStatus write(const WristCurrents& currents);

  const WristState& state() const { return state_; }

 private:
  DeviceStatus drive(bool finite, const WristCurrents& currents);
  DeviceStatus send(bool enable, const Vec3& current_A);
  void mark_disconnected();

  WristParams params_;
  ByteStream& stream_;
  WristDriverOptions options_;
  WristState state_;
  WristFrameParser parser_;
  std::uint16_t seq_ = 0;
  std::optional<std::uint16_t> last_state_seq_;
  std::optional<std::uint16_t> last_ack_;
  ReplyWatch watch_;
  Nanos last_state_time_{0};
  bool clear_requested_ = false;
};

}  // namespace falconry::devices
