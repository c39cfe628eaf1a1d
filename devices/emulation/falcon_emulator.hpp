// The device side of the Falcon protocol, behind the same transport interface
// the USB driver uses: it answers the bootloader handshake, echoes the image,
// boots, homes, and streams encoder counts of a simulated mechanism driven by
// the motor commands it receives. Faults can be injected.
//
// Time comes from the clock it is given: the mechanism is advanced to
// clock.now() whenever the host touches the transport.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <random>

#include "core/clock.hpp"
#include "devices/emulation/falcon_mechanism.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/falcon/falcon_protocol.hpp"
#include "devices/transport/byte_stream.hpp"
#include "devices/transport/timed_byte_queue.hpp"

namespace falconry::devices {

// The FTDI control requests, to make one of them fail.
enum class ControlRequest : std::uint8_t { none, purge, latency_timer, baud_rate, line, dtr, rts };

struct EmulatorFaults {
  // the `occurrence`-th call (1-based) of `failing_request` fails
  ControlRequest failing_request = ControlRequest::none;
  int occurrence = 1;
  bool unplugged = false;            // every call fails as if the cable were pulled
  bool stalled = false;              // takes bytes, never answers
  bool silent_bootloader = false;    // the wake request is never answered
  bool wrong_sync_echo = false;      // step 5 answers something other than 41
  long corrupt_echo_at = -1;         // image byte whose echo is flipped (-1: none)
  bool corrupt_echo_once = false;    // only in the first download
  bool image_does_not_boot = false;  // takes the image, then never runs it
  double garbage_probability = 0.0;  // per reply: chance of random bytes before it
  std::size_t short_read_max = 0;    // > 0: a read returns at most this many bytes
  // mid-run faults
  bool powered_off = false;            // nothing answers, the motors are off, and the firmware and the
                                       // homing are lost: the bootloader runs when power returns
  double reply_loss_probability = 0.0; // per command: its report never comes
  int frozen_axis = -1;                // 0..2: this axis's counter stops where it is
  std::array<std::int16_t, 3> encoder_offset{};  // added to the counters, which wrap at 16 bits
  int never_homes_axis = -1;           // 0..2: this axis never reports homed
  int failing_writes = 0;              // the next this many writes fail (a transfer error)
  double bit_flip_probability = 0.0;   // per report byte: one bit flipped (the frame has no checksum)
};

struct EmulatorOptions {
  MechanismParams mechanism{};
  Nanos reply_latency{std::chrono::microseconds(500)};  // command in -> report readable
  Nanos torque_watchdog{std::chrono::milliseconds(3)};  // no command for longer: torque off
  bool firmware_preloaded = false;   // as if it kept power since an earlier run
  bool wake_reply_leading_zero = false;
  Nanos bootloader_delay{0};  // after the reset edge the bootloader ignores bytes this long
  std::uint32_t seed = 1;
  // start position, device frame (the workspace centre by default)
  Vec3 start_device_m = Vec3::Zero();
};

class FalconEmulator final : public FalconTransport {
 public:
  FalconEmulator(const FalconModel& model, Clock& clock, const EmulatorOptions& options = {});

  void set_actor(GripActor* actor) { actor_ = actor; }
  EmulatorFaults& faults() { return faults_; }
  // any thread (the window's keys press an emulated device's buttons)
  void set_buttons(std::uint8_t buttons) { buttons_.store(buttons & kButtonsMask, std::memory_order_relaxed); }

  // what a test or a UI can look at
  bool firmware_running() const { return mode_ == Mode::runtime; }
  std::size_t image_bytes_received() const { return image_bytes_; }
  std::uint8_t leds() const { return last_command_.leds; }
  bool homing_mode() const { return last_command_.homing; }
  const std::array<bool, 3>& homed() const { return homed_; }
  const Vec3& motor_torque_Nm() const { return applied_torque_; }
  bool torque_enabled() const { return torque_on_; }
  std::uint64_t commands_received() const { return commands_; }
  const FalconMechanism& mechanism() const { return mechanism_; }
  std::array<std::int16_t, 3> encoder_counts() const;

  // FalconTransport
  std::string describe() const override { return "emulated Falcon"; }
  Status purge() override;
  Status set_latency_timer_ms(int ms) override;
  Status set_baud_rate(int baud) override;
  Status set_line_8n1_no_flow_control() override;
  Status set_dtr(bool high) override;
  Status set_rts(bool high) override;
  IoResult write(std::span<const std::uint8_t> bytes) override;
  IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;

 private:
  enum class Mode : std::uint8_t { bootloader, loading, runtime };

  void advance_to(Nanos now);
  void lose_power();
  void on_byte(std::uint8_t byte, Nanos now);
  void on_command(const FalconCommand& command, Nanos now);
  Status control(ControlRequest request, const char* what);

  const FalconModel& model_;
  Clock& clock_;
  EmulatorOptions options_;
  EmulatorFaults faults_;
  FalconMechanism mechanism_;
  GripActor* actor_ = nullptr;
  std::mt19937 rng_;

  // serial line as the host set it
  int baud_ = 9600;
  bool dtr_ = false;
  Mode mode_ = Mode::bootloader;
  bool awake_ = false;
  Nanos reset_time_{0};
  std::array<std::uint8_t, 3> wake_window_{};
  std::size_t image_bytes_ = 0;

  // runtime
  FalconFrameParser parser_;
  FalconCommand last_command_{};
  Nanos last_command_time_{0};
  Nanos simulated_until_{0};
  Vec3 applied_torque_ = Vec3::Zero();
  bool torque_on_ = false;
  std::uint64_t commands_ = 0;
  std::array<int, 7> control_calls_{};
  std::atomic<std::uint8_t> buttons_{0};
  std::array<bool, 3> homed_{};
  std::int16_t frozen_count_ = 0;
  bool frozen_ = false;
  Vec3 encoder_reference_rad_ = Vec3::Zero();  // arm angle that reads count 0
  Vec3 theta_at_last_command_ = Vec3::Zero();  // for the homing index crossing

  // bytes to the host, each with the time it becomes readable
  TimedByteQueue<1 << 15> to_host_;
};

}  // namespace falconry::devices
