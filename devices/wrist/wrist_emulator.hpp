// The wrist motor controller, emulated behind the same byte pipe the USB
// transport offers: protocol v1 (docs/wrist-protocol.md), three DC motors on
// gearheads with inertia and friction, quantised encoders, the device-side
// watchdog, and injected faults.
#pragma once

#include <cstdint>
#include <random>

#include "core/clock.hpp"
#include "devices/transport/byte_stream.hpp"
#include "devices/wrist/wrist_kinematics.hpp"
#include "devices/transport/timed_byte_queue.hpp"
#include "devices/wrist/wrist_protocol.hpp"

namespace falconry::devices {

// Whatever twists the wrist's joints from outside (the operator's fingers).
class JointActor {
 public:
  virtual ~JointActor() = default;
  virtual Vec3 torque_Nm(Nanos t, const Vec3& q_rad, const Vec3& qd_rad_s) = 0;
};

// Chosen values for a small coreless motor and a light wrist link.
struct WristDynamics {
  double rotor_inertia_kg_m2 = 6.0e-8;  // seen through the gear: times gear_ratio^2
  double link_inertia_kg_m2 = 2.0e-5;
  double viscous_Nm_s = 2.0e-4;  // joint side
  double coulomb_Nm = 3.0e-3;    // joint side, gear friction
  double coulomb_smoothing_rad_s = 0.05;
  double stop_stiffness_Nm_rad = 5.0;
  double stop_damping_Nm_s = 5.0e-3;
  Nanos substep{std::chrono::microseconds(250)};
};

struct WristEmulatorFaults {
  bool unplugged = false;
  bool stalled = false;                 // takes frames, never answers
  double corrupt_probability = 0.0;     // per state frame: one byte flipped on the wire
  double drop_command_probability = 0.0;
  double drop_state_probability = 0.0;
  bool overcurrent = false;             // the next enabled command trips the overcurrent fault
};

struct WristEmulatorOptions {
  WristDynamics dynamics{};
  Nanos reply_latency{std::chrono::microseconds(300)};
  std::uint32_t firmware_id = 0x00010000;
  std::uint32_t seed = 1;
  Vec3 initial_q_rad = Vec3::Zero();  // where the joints are at power-on
};

class WristEmulator final : public ByteStream {
 public:
  WristEmulator(const WristParams& params, Clock& clock, const WristEmulatorOptions& options = {});

  void set_actor(JointActor* actor) { actor_ = actor; }
  WristEmulatorFaults& faults() { return faults_; }

  const Vec3& q_rad() const { return q_; }
  const Vec3& qd_rad_s() const { return qd_; }
  const Vec3& current_A() const { return current_; }  // what the motors carry now
  std::uint16_t fault_bits() const { return faults_latched_; }
  bool enabled() const { return enabled_; }
  std::uint64_t commands_received() const { return commands_; }
  std::uint64_t crc_errors_seen() const { return parser_.crc_errors(); }

  std::string describe() const override { return "emulated wrist controller"; }
  IoResult write(std::span<const std::uint8_t> bytes) override;
  IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;

 private:
  void advance_to(Nanos now);
  void on_frame(const WristFrame& frame, Nanos now);
  void send(WristFrame frame, Nanos now);
  bool chance(double p);

  WristParams params_;
  Clock& clock_;
  WristEmulatorOptions options_;
  WristEmulatorFaults faults_;
  JointActor* actor_ = nullptr;
  std::mt19937 rng_;
  WristFrameParser parser_;
  TimedByteQueue<1 << 12> to_host_;

  Vec3 q_ = Vec3::Zero();
  Vec3 qd_ = Vec3::Zero();
  Vec3 current_ = Vec3::Zero();
  Nanos simulated_until_{0};
  Nanos last_command_{0};
  Nanos watchdog_{std::chrono::milliseconds(5)};
  bool session_ = false;  // a hello was received
  bool enabled_ = false;
  std::uint16_t faults_latched_ = 0;
  std::uint16_t faults_transient_ = 0;
  std::uint16_t state_seq_ = 0;
  std::uint16_t last_command_seq_ = 0;
  bool have_command_seq_ = false;
  std::uint64_t commands_ = 0;
  std::uint64_t crc_reported_ = 0;
};

}  // namespace falconry::devices
