#include "devices/wrist/wrist_driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace falconry::devices {

const char* to_string(WristPhase phase) {
  switch (phase) {
    case WristPhase::opened: return "opened";
    case WristPhase::configured: return "configured";
    case WristPhase::active: return "active";
    case WristPhase::disconnected: return "disconnected";
  }
  return "unknown";
}

WristDriver::WristDriver(const WristParams& params, ByteStream& stream, WristDriverOptions options)
    : params_(params), stream_(stream), options_(options), watch_(options.silence) {}

WristDriver::~WristDriver() {
  if (state_.phase != WristPhase::disconnected && state_.phase != WristPhase::opened) send(false, Vec3::Zero());
}

void WristDriver::mark_disconnected() {
  if (state_.phase == WristPhase::disconnected) return;
  const bool driven = state_.phase == WristPhase::active || state_.phase == WristPhase::configured;
  state_.phase = WristPhase::disconnected;
  state_.joints_valid = false;
  if (driven) {  // a last disabled command, if the bus still takes it
    WristCommandFrame off;
    off.seq = seq_++;
    (void)stream_.write(encode(off).view());
  }
  state_.torque_Nm.setZero();
  state_.current_A.setZero();
}

Status WristDriver::configure() {
  const std::string who = stream_.describe();
  std::optional<WristHelloReply> reply;
  for (int attempt = 0; attempt < options_.hello_attempts && !reply; ++attempt) {
    WristHello hello;
    hello.seq = seq_++;
    hello.watchdog_ms = options_.watchdog_ms;
    const WristFrame f = encode(hello);
    if (stream_.write(f.view()).status == IoStatus::disconnected) {
      return Status::error(who + " is unplugged: connect the wrist controller's USB cable");
    }
    std::array<std::uint8_t, 128> buf;
    while (!reply) {
      const IoResult r = stream_.read(buf, options_.hello_timeout);
      if (r.status == IoStatus::disconnected) return Status::error(who + " disconnected during the hello");
      if (r.bytes == 0) break;
      parser_.feed(std::span(buf).first(r.bytes), [&](const WristFrame& frame) {
        if (auto h = decode_hello_reply(frame); h && h->seq == hello.seq) reply = h;
      });
    }
  }
  if (!reply) {
    if (parser_.foreign_version() != 0) {
      return Status::error(who + " speaks protocol version " + std::to_string(parser_.foreign_version()) +
                           "; this Falconry speaks version " + std::to_string(kWristProtocolVersion) +
                           ". Update the controller's firmware or Falconry (docs/wrist-protocol.md)");
    }
    return Status::error(who + " did not answer the hello (" + std::to_string(options_.hello_attempts) +
                         " tries, " + std::to_string(parser_.crc_errors()) +
                         " frames with a bad CRC). Check its power and USB cable");
  }
  if (reply->joints != 3) {
    return Status::error(who + " drives " + std::to_string(reply->joints) + " motors; the wrist needs 3");
  }
  if (std::lround(params_.counts_per_motor_rev) != static_cast<long>(reply->counts_per_motor_rev)) {
    return Status::error(who + " counts " + std::to_string(reply->counts_per_motor_rev) +
                         " per motor turn but the configuration says " +
                         std::to_string(std::lround(params_.counts_per_motor_rev)) +
                         ": fix motor.counts_per_motor_rev in falcon_wrist.toml");
  }
  if (params_.max_current_A * 1000.0 > reply->max_current_mA + 0.5) {
    return Status::error(who + " allows at most " + std::to_string(reply->max_current_mA) +
                         " mA but the configuration asks for " +
                         std::to_string(std::lround(params_.max_current_A * 1000.0)) +
                         ": lower motor.max_current_A in falcon_wrist.toml");
  }
  state_.controller = *reply;
  state_.phase = WristPhase::configured;
  return Status::ok();
}

Status WristDriver::activate() {
  if (state_.phase == WristPhase::active) return Status::ok();
  if (state_.phase != WristPhase::configured) {
    return Status::error(std::string("cannot drive the wrist: it is ") + to_string(state_.phase) +
                         " (configure it first)");
  }
  state_.phase = WristPhase::active;
  state_.joints_valid = false;
  watch_.restart();
  clear_requested_ = true;  // start without faults left from before
  return Status::ok();
}

void WristDriver::deactivate() {
  if (state_.phase == WristPhase::active) state_.phase = WristPhase::configured;
  write(Vec3::Zero());
}

DeviceStatus WristDriver::read(Nanos now) {
  if (state_.phase == WristPhase::disconnected) return DeviceStatus::disconnected;
  std::array<std::uint8_t, 256> buf;
  std::optional<WristStateFrame> newest;
  const IoStatus io = drain(stream_, buf, state_.transport_errors, [&](std::span<const std::uint8_t> bytes) {
    parser_.feed(bytes, [&](const WristFrame& frame) {
      const auto s = decode_state(frame);
      if (!s) return;
      // one state per command: a lost state hides one acknowledgement, so
      // only the acknowledgements missing beyond the lost states are lost commands
      std::uint16_t states_missing = 0;
      if (last_state_seq_) {
        states_missing = static_cast<std::uint16_t>(s->seq - *last_state_seq_ - 1);
        state_.states_lost += states_missing;
      }
      if (last_ack_) {
        const auto gap = static_cast<std::uint16_t>(s->ack_seq - *last_ack_);
        if (gap > 1 && gap < 0x8000 && gap - 1u > states_missing) state_.commands_lost += gap - 1u - states_missing;
      }
      last_state_seq_ = s->seq;
      last_ack_ = s->ack_seq;
      newest = s;
      ++state_.states;
    });
  });
  if (io == IoStatus::disconnected) {
    mark_disconnected();
    return DeviceStatus::disconnected;
  }
  state_.crc_errors = parser_.crc_errors();
  std::uint32_t faults = io == IoStatus::error ? kDeviceFaultTransfer : 0u;
  if (newest) {
    watch_.heard(now);
    const Vec3 previous = state_.q_rad;
    for (int i = 0; i < 3; ++i) {
      state_.q_rad[i] = wrist_angle_rad(params_, newest->encoder[i]);
      state_.measured_current_A[i] = newest->current_mA[i] / 1000.0;
    }
    if (state_.phase == WristPhase::active) state_.joints_valid = true;
    if (!watch_.resumed() && now > last_state_time_ && state_.states > 1) {
      state_.qd_rad_s = (state_.q_rad - previous) / to_seconds(now - last_state_time_);
    } else {
      state_.qd_rad_s.setZero();
    }
    last_state_time_ = now;
    state_.faults = newest->faults;
    // the watchdog only says commands stopped; they flow again, so clear it
    // (overcurrent and encoder faults wait for the user's clear)
    const std::uint16_t latched = state_.faults & kWristLatchedFaults;
    if (latched == kWristFaultWatchdog && state_.phase == WristPhase::active && !clear_requested_) {
      clear_requested_ = true;
      ++state_.watchdog_clears;
    }
  } else if (const auto verdict = watch_.quiet(now); verdict == ReplyWatch::Verdict::timed_out &&
                                                     state_.phase == WristPhase::active) {
    mark_disconnected();
    return DeviceStatus::disconnected;
  } else if (verdict != ReplyWatch::Verdict::answering && state_.phase == WristPhase::active) {
    faults |= kDeviceFaultSilent;
  }
  state_.silences = watch_.silences();
  const std::uint16_t w = state_.faults;
  faults |= (w & kWristFaultWatchdog ? kDeviceFaultWristWatchdog : 0u) |
            (w & kWristFaultOvercurrent ? kDeviceFaultWristOvercurrent : 0u) |
            (w & kWristFaultEncoder ? kDeviceFaultWristEncoder : 0u) |
            (w & kWristFaultUndervoltage ? kDeviceFaultWristUndervoltage : 0u) |
            (w & (kWristFaultCrc | kWristFaultSequenceGap) ? kDeviceFaultWristLink : 0u);
  state_.device_faults = faults;
  const bool zero = faults & kDeviceFaultsZeroing;
  return zero || (state_.faults & kWristLatchedFaults) ? DeviceStatus::error : DeviceStatus::ok;
}

DeviceStatus WristDriver::write(const Vec3& joint_torque_Nm) {
  return drive(joint_torque_Nm.allFinite(), wrist_currents(params_, joint_torque_Nm));
}

DeviceStatus WristDriver::write(const WristCurrents& currents) {
  return drive(currents.current_A.allFinite() && currents.torque_Nm.allFinite(), currents);
}

DeviceStatus WristDriver::drive(bool finite, const WristCurrents& currents) {
  if (state_.phase == WristPhase::disconnected) return DeviceStatus::disconnected;
  const bool on = state_.phase == WristPhase::active && finite && !watch_.silent();
  const WristCurrents c = on ? currents : WristCurrents{};
  state_.torque_Nm = c.torque_Nm;
  state_.current_A = c.current_A;
  state_.saturated = c.saturated;
  return send(on, c.current_A);
}

DeviceStatus WristDriver::send(bool enable, const Vec3& current_A) {
  WristCommandFrame cmd;
  cmd.seq = seq_++;
  cmd.enable = enable;
  cmd.clear_faults = clear_requested_;
  clear_requested_ = false;
  for (int i = 0; i < 3; ++i) {
    cmd.current_mA[i] = static_cast<std::int16_t>(std::lround(std::clamp(current_A[i], -30.0, 30.0) * 1000.0));
  }
  const DeviceStatus status = device_status(stream_.write(encode(cmd).view()).status);
  if (status == DeviceStatus::disconnected) mark_disconnected();
  if (status == DeviceStatus::error) {
    ++state_.transport_errors;
    state_.device_faults |= kDeviceFaultTransfer;
  }
  return status;
}

}  // namespace falconry::devices
