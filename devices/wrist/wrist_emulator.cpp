#include "devices/wrist/wrist_emulator.hpp"

#include <algorithm>
#include <cmath>

namespace falconry::devices {

WristEmulator::WristEmulator(const WristParams& params, Clock& clock, const WristEmulatorOptions& options)
    : params_(params), clock_(clock), options_(options), rng_(options.seed) {
  simulated_until_ = clock_.now();
  q_ = options.initial_q_rad;
}

bool WristEmulator::chance(double p) { return p > 0.0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

void WristEmulator::advance_to(Nanos now) {
  const WristDynamics& d = options_.dynamics;
  const double inertia = params_.gear_ratio * params_.gear_ratio * d.rotor_inertia_kg_m2 + d.link_inertia_kg_m2;
  const double Nm_per_A = params_.gear_ratio * params_.gear_efficiency * params_.torque_constant_Nm_A;
  while (simulated_until_ < now) {
    // the device-side watchdog: commands stopped, so the currents are cut
    if (enabled_ && simulated_until_ - last_command_ > watchdog_) {
      enabled_ = false;
      faults_latched_ |= kWristFaultWatchdog;
    }
    if (!enabled_ || faults_.stalled) current_.setZero();
    const Nanos step = std::min(d.substep, now - simulated_until_);
    const double h = to_seconds(step);
    const Vec3 external = actor_ ? actor_->torque_Nm(simulated_until_, q_, qd_) : Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      double tau = Nm_per_A * current_[i] + external[i] - d.viscous_Nm_s * qd_[i] -
                   d.coulomb_Nm * std::tanh(qd_[i] / d.coulomb_smoothing_rad_s);
      const double below = params_.joint_min_rad[i] - q_[i], above = q_[i] - params_.joint_max_rad[i];
      if (below > 0) tau += d.stop_stiffness_Nm_rad * below - d.stop_damping_Nm_s * qd_[i];
      if (above > 0) tau -= d.stop_stiffness_Nm_rad * above + d.stop_damping_Nm_s * qd_[i];
      qd_[i] += h * tau / inertia;
      q_[i] += h * qd_[i];
    }
    simulated_until_ += step;
  }
}

void WristEmulator::send(WristFrame frame, Nanos now) {
  if (chance(faults_.corrupt_probability)) {
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, frame.size - 1)(rng_);
    frame.bytes[at] ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
  }
  to_host_.push_all(frame.view(), now + options_.reply_latency);
}

void WristEmulator::on_frame(const WristFrame& frame, Nanos now) {
  if (auto hello = decode_hello(frame)) {
    watchdog_ = std::chrono::milliseconds(std::clamp<int>(hello->watchdog_ms, 2, 100));
    session_ = true;
    enabled_ = false;
    have_command_seq_ = false;
    WristHelloReply reply;
    reply.seq = hello->seq;
    reply.counts_per_motor_rev = static_cast<std::uint32_t>(params_.counts_per_motor_rev);
    reply.max_current_mA = static_cast<std::uint16_t>(std::lround(params_.max_current_A * 1000.0));
    reply.firmware_id = options_.firmware_id;
    send(encode(reply), now);
    return;
  }
  const auto command = decode_command(frame);
  if (!command || !session_) return;
  if (chance(faults_.drop_command_probability)) return;  // lost on the bus
  ++commands_;
  if (have_command_seq_ && command->seq != static_cast<std::uint16_t>(last_command_seq_ + 1)) {
    faults_transient_ |= kWristFaultSequenceGap;
  }
  last_command_seq_ = command->seq;
  have_command_seq_ = true;
  last_command_ = now;
  if (command->clear_faults) faults_latched_ = 0;
  if (command->enable && faults_.overcurrent) {
    faults_latched_ |= kWristFaultOvercurrent;
    faults_.overcurrent = false;
  }
  enabled_ = command->enable && (faults_latched_ & kWristLatchedFaults) == 0;
  for (int i = 0; i < 3; ++i) {
    const double wanted = command->current_mA[i] / 1000.0;
    current_[i] = enabled_ ? std::clamp(wanted, -params_.max_current_A, params_.max_current_A) : 0.0;
  }
  if (parser_.crc_errors() != crc_reported_) {
    faults_transient_ |= kWristFaultCrc;
    crc_reported_ = parser_.crc_errors();
  }
  WristStateFrame state;
  state.seq = state_seq_++;  // a state lost on the bus still used its number
  if (chance(faults_.drop_state_probability)) return;
  state.ack_seq = command->seq;
  state.device_time_us = static_cast<std::uint32_t>(now.count() / 1000);
  const double counts_per_rad = params_.counts_per_motor_rev * params_.gear_ratio / (2.0 * M_PI);
  for (int i = 0; i < 3; ++i) {
    state.encoder[i] = static_cast<std::int32_t>(std::floor(q_[i] * counts_per_rad));
    state.current_mA[i] = static_cast<std::int16_t>(std::lround(current_[i] * 1000.0));
  }
  state.faults = static_cast<std::uint16_t>(faults_latched_ | faults_transient_ | (enabled_ ? 0 : kWristFaultDisabled));
  faults_transient_ = 0;
  send(encode(state), now);
}

IoResult WristEmulator::write(std::span<const std::uint8_t> bytes) {
  if (faults_.unplugged) return {IoStatus::disconnected, 0};
  const Nanos now = clock_.now();
  advance_to(now);
  if (!faults_.stalled) parser_.feed(bytes, [&](const WristFrame& f) { on_frame(f, now); });
  return {IoStatus::ok, bytes.size()};
}

IoResult WristEmulator::read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) {
  if (faults_.unplugged) return {IoStatus::disconnected, 0};
  return {IoStatus::ok, emulated_read(to_host_, clock_, buffer, timeout, buffer.size(),
                                      [this](Nanos t) { advance_to(t); })};
}

}  // namespace falconry::devices
