#include "devices/falcon/falcon_driver.hpp"

#include <cmath>
#include <string>

#include "core/low_pass.hpp"

namespace falconry::devices {

const char* to_string(FalconPhase phase) {
  switch (phase) {
    case FalconPhase::opened: return "opened";
    case FalconPhase::firmware_ready: return "firmware ready";
    case FalconPhase::homed: return "homed";
    case FalconPhase::active: return "active";
    case FalconPhase::disconnected: return "disconnected";
  }
  return "unknown";
}

FalconDriver::FalconDriver(const FalconModel& model, FalconTransport& transport, FalconDriverOptions options)
    : model_(model), transport_(transport), options_(options), parser_(is_report_frame), watch_(options.silence) {}

FalconDriver::~FalconDriver() {
  if (state_.phase != FalconPhase::disconnected) send(FalconCommand{});
}

Status FalconDriver::load_firmware(std::span<const std::uint8_t> image, const HandshakeOptions& options,
                                   bool always) {
  if (!always && firmware_running(transport_)) {
    state_.phase = FalconPhase::firmware_ready;
    return Status::ok();
  }
  Status s = download_firmware(transport_, image, options);
  if (s) state_.phase = FalconPhase::firmware_ready;
  return s;
}

Status FalconDriver::home(Clock& clock, const HomingOptions& options,
                          const std::function<void(const HomingProgress&)>& progress) {
  if (state_.phase == FalconPhase::opened) {
    return Status::error("homing needs running firmware; load it first");
  }
  if (state_.phase == FalconPhase::disconnected) {
    return Status::error(transport_.describe() + " is disconnected; plug it back in and start again");
  }
  homing_ = true;
  watch_.restart();
  // only bits from reports that arrive from now on count (a reload resets homing)
  state_.homed = {};
  const Nanos start = clock.now();
  Nanos next = start;
  Nanos next_progress = start;
  HomingProgress p;
  while (true) {
    const Nanos now = clock.now();
    read(now);
    if (state_.phase == FalconPhase::disconnected) {
      homing_ = false;
      return Status::error("homing: " + transport_.describe() + " " + state_.disconnect_reason +
                           ". Check the USB cable and the power supply, then start again");
    }
    p.homed = state_.homed;
    p.elapsed = now - start;
    const int homed = int(p.homed[0]) + int(p.homed[1]) + int(p.homed[2]);
    if (progress && now >= next_progress) {
      progress(p);
      next_progress += options.progress_interval;
    }
    if (homed == 3) break;
    if (cancel_.load(std::memory_order_acquire)) {
      homing_ = false;
      write(Vec3::Zero());
      return Status::error("homing stopped before it finished (a signal, or the window closed); the Falcon is at "
                           "zero force");
    }
    if (p.elapsed > options.timeout) {
      homing_ = false;
      std::string missing;
      for (int i = 0; i < 3; ++i) {
        if (!p.homed[i]) missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1);
      }
      return Status::error("homing: after " + std::to_string(to_seconds(options.timeout)) + " s axis " + missing +
                           " never reported homed. Pull the grip all the way out toward you, then push it all "
                           "the way in, and hold it there a moment");
    }
    // red until an axis homes, then blue; blink at 2 Hz so the user sees it is waiting
    const bool blink_on = (p.elapsed.count() / 250'000'000) % 2 == 0;
    state_.leds = blink_on ? (homed == 0 ? kLedRed : kLedBlue) : 0;
    write(Vec3::Zero());
    next += options.period;
    clock.sleep_until(next);
  }
  homing_ = false;
  if (progress) progress(p);
  state_.leds = kLedGreen;
  fk_state_.warm = false;
  have_last_pose_ = false;
  have_last_encoder_ = false;  // the counters were reset at the index
  have_encoder_rate_ = false;
  implausible_in_row_ = 0;
  latched_ = 0;
  state_.phase = FalconPhase::homed;
  write(Vec3::Zero());
  return Status::ok();
}

Status FalconDriver::activate() {
  if (state_.phase == FalconPhase::active) return Status::ok();
  if (state_.phase != FalconPhase::homed) {
    return Status::error(std::string("cannot send forces: the Falcon is ") + to_string(state_.phase) +
                         " (it must be homed first)");
  }
  state_.phase = FalconPhase::active;
  watch_.restart();
  // reports that come before the loop's first command (answers to homing's
  // last packets, queued while the other Falcon of a stylus homed) are of a
  // grip that has moved since: the first read drops them
  stale_reports_ = true;
  have_last_encoder_ = false;
  have_encoder_rate_ = false;
  have_last_pose_ = false;
  return Status::ok();
}

void FalconDriver::deactivate() {
  if (state_.phase == FalconPhase::active) state_.phase = FalconPhase::homed;
  write(Vec3::Zero());
}

void FalconDriver::clear_faults() {
  if (!(latched_ & kDeviceFaultEncoderLatched)) return;
  latched_ &= ~kDeviceFaultEncoderLatched;
  implausible_in_row_ = 0;
  have_last_encoder_ = false;
  have_encoder_rate_ = false;
  have_last_pose_ = false;
}

namespace {
constexpr double kQuantisationCounts = 3.0;
// a rate differenced over less than this would amplify one count of
// quantisation into a large velocity (two reads close together at start)
constexpr Nanos kMinRateInterval{500'000};
}

double FalconDriver::max_encoder_step(Nanos dt) const {
  return options_.arm_top_speed_rad_s * to_seconds(dt) / model_.rad_per_count() + kQuantisationCounts;
}

double FalconDriver::max_encoder_surprise(Nanos dt, double rate_counts_s) const {
  const double s = to_seconds(dt);
  return 0.5 * options_.arm_top_acceleration_rad_s2 * s * s / model_.rad_per_count()  // the top acceleration
         + std::abs(rate_counts_s) * s                                              // which command a report answers
         + 2.0 * s / rate_interval_s_                                               // the rate's own quantisation
         + kQuantisationCounts;
}

void FalconDriver::mark_disconnected(const char* reason) {
  // a last zero packet, if the bus still takes it
  if (state_.phase != FalconPhase::disconnected) transport_.write(encode_command(FalconCommand{}));
  state_.disconnect_reason = reason;
  state_.phase = FalconPhase::disconnected;
  state_.position_valid = false;
  state_.force_N.setZero();
  state_.torque_Nm.setZero();
  state_.commands = MotorCommands{};
}

DeviceStatus FalconDriver::read(Nanos now) {
  if (state_.phase == FalconPhase::disconnected) return DeviceStatus::disconnected;
  std::array<std::uint8_t, 256> buf;
  bool fresh = false;
  FalconReport newest;
  const IoStatus io = drain(transport_, buf, state_.transport_errors, [&](std::span<const std::uint8_t> bytes) {
    parser_.feed(bytes, [&](const FalconPacket& frame) {
      if (auto report = decode_report(frame)) {
        newest = *report;
        fresh = true;
      }
    });
  });
  if (io == IoStatus::disconnected) {
    mark_disconnected("was unplugged (the USB device is gone)");
    return DeviceStatus::disconnected;
  }
  state_.discarded_bytes = parser_.discarded_bytes();
  if (stale_reports_) {
    stale_reports_ = false;
    fresh = false;
  }
  std::uint32_t faults = io == IoStatus::error ? kDeviceFaultTransfer : 0u;
  last_read_time_ = now;
  if (fresh) {
    watch_.heard(now);
    // sampled when the last command sent arrived (or now, before any)
    const Nanos sampled = command_sent_ ? last_command_time_ : now;
    // after a silence the velocity starts again from the next two poses
    if (watch_.resumed()) have_last_pose_ = false;
    ++state_.reports;
    state_.last_report_time = now;
    state_.buttons = newest.buttons;
    if (state_.phase == FalconPhase::homed || state_.phase == FalconPhase::active) {
      if (plausible(newest, sampled)) {
        // a rate across held reports is no velocity to predict the next by
        const bool after_held = implausible_in_row_ > 0;
        implausible_in_row_ = 0;
        take_report(newest, sampled, !after_held);
      } else {
        ++state_.rejected_reports;
        faults |= kDeviceFaultEncoderStep;
        // the prediction may be what was wrong: judge the next by speed alone
        have_encoder_rate_ = false;
        if (++implausible_in_row_ >= options_.implausible_in_row_to_fault) {
          const bool unhomed = !(newest.homed[0] && newest.homed[1] && newest.homed[2]);
          latched_ |= unhomed ? kDeviceFaultHomingLost : kDeviceFaultEncoderLatched;
        }
      }
    } else {
      state_.encoder = newest.encoder;
      state_.homed = newest.homed;
    }
  } else if (const auto verdict = watch_.quiet(now); verdict == ReplyWatch::Verdict::timed_out) {
    mark_disconnected("stopped answering (unplugged, powered off, or its firmware was reset)");
    return DeviceStatus::disconnected;
  } else if (verdict == ReplyWatch::Verdict::silent) {
    faults |= kDeviceFaultSilent;
  }
  state_.silences = watch_.silences();
  state_.resyncs = watch_.resyncs();
  if (latched_) state_.position_valid = false;
  state_.faults = faults | latched_;
  const bool zero = faults & kDeviceFaultsZeroing;
  return zero || latched_ ? DeviceStatus::error : DeviceStatus::ok;
}

bool FalconDriver::plausible(const FalconReport& r, Nanos sampled) const {
  // the counters restart at the index: an unhomed axis while running is a reset, or a flipped bit
  if (!(r.homed[0] && r.homed[1] && r.homed[2])) return false;
  if (!have_last_encoder_) return true;
  const Nanos dt = sampled - last_encoder_time_;
  const double step_bound = max_encoder_step(dt);
  for (std::size_t i = 0; i < 3; ++i) {
    const double step = double(r.encoder[i]) - double(state_.encoder[i]);
    if (std::abs(step) > step_bound) return false;
    if (have_encoder_rate_ && std::abs(step - encoder_rate_[i] * to_seconds(dt)) > max_encoder_surprise(dt, encoder_rate_[i]))
      return false;
  }
  return true;
}

void FalconDriver::take_report(const FalconReport& r, Nanos sampled, bool rate) {
  // the rate over at least kMinRateInterval, from the report that began it
  if (!rate || !have_last_encoder_) {
    have_rate_anchor_ = false;
    have_encoder_rate_ = false;
  }
  if (!have_rate_anchor_) {
    have_rate_anchor_ = true;
    rate_anchor_time_ = sampled;
    rate_anchor_encoder_ = r.encoder;
  } else if (sampled - rate_anchor_time_ >= kMinRateInterval) {
    rate_interval_s_ = to_seconds(sampled - rate_anchor_time_);
    for (std::size_t i = 0; i < 3; ++i)
      encoder_rate_[i] = (double(r.encoder[i]) - double(rate_anchor_encoder_[i])) / rate_interval_s_;
    have_encoder_rate_ = true;
    rate_anchor_time_ = sampled;
    rate_anchor_encoder_ = r.encoder;
  }
  state_.encoder = r.encoder;
  state_.homed = r.homed;
  have_last_encoder_ = true;
  last_encoder_time_ = sampled;
  if (!latched_) update_pose(sampled);
}

void FalconDriver::update_pose(Nanos sampled) {
  for (int i = 0; i < 3; ++i) state_.theta_rad[i] = encoder_to_angle_rad(model_, state_.encoder[i]);
  const FkResult fk = forward_kinematics(model_, state_.theta_rad, fk_state_, options_.fk);
  if (fk.status != FkStatus::converged) {
    ++state_.fk_failures;
    state_.position_valid = false;
    have_last_pose_ = false;
    return;
  }
  const Vec3 previous = state_.position_m;
  state_.position_mech_m = fk.position_m;
  state_.position_m = mechanism_to_device(model_, fk.position_m);
  state_.dx_dtheta = fk.dx_dtheta;
  state_.position_valid = true;
  if (!have_last_pose_) {
    state_.velocity_m_s.setZero();
  } else if (sampled > last_pose_time_) {
    const double dt = to_seconds(sampled - last_pose_time_);
    const double alpha = low_pass_factor(dt, options_.velocity_cutoff_hz);
    state_.velocity_m_s += alpha * ((state_.position_m - previous) / dt - state_.velocity_m_s);
  }  // else two reports of one sampling time: no interval to difference over
  last_pose_time_ = sampled;
  have_last_pose_ = true;
}

DeviceStatus FalconDriver::write(const Vec3& force_N) {
  if (!force_N.allFinite()) return write(MotorCommands{}, Vec3::Zero(), Vec3::Zero());
  const Vec3 torque = joint_torques_Nm(state_.dx_dtheta, device_vector_to_mechanism(force_N));
  const MotorCommands commands = motor_commands(torque);
  if (commands.scale == 0.0) return write(commands, Vec3::Zero(), Vec3::Zero());  // beyond double precision
  return write(commands, commands.scale * torque, commands.scale * force_N);
}

DeviceStatus FalconDriver::write(const MotorCommands& commands, const Vec3& torque_Nm, const Vec3& force_N) {
  if (state_.phase == FalconPhase::disconnected) return DeviceStatus::disconnected;
  FalconCommand command;
  command.leds = state_.leds;
  command.homing = homing_;
  const bool render = rendering();
  if (render) {
    state_.torque_Nm = torque_Nm;
    state_.commands = commands;
    if (commands.saturated) ++state_.saturated_ticks;
    state_.force_N = force_N;
    command.motor = commands.counts;
  } else {
    state_.torque_Nm.setZero();
    state_.commands = MotorCommands{};
    state_.force_N.setZero();
  }
  return send(command);
}

bool FalconDriver::rendering() const {
  return state_.phase == FalconPhase::active && state_.position_valid && !watch_.silent() && !latched_;
}

DeviceStatus FalconDriver::send(const FalconCommand& command) {
  const FalconPacket packet = encode_command(command);
  last_command_time_ = last_read_time_;
  command_sent_ = true;
  const DeviceStatus status = device_status(transport_.write(packet).status);
  if (status == DeviceStatus::disconnected) mark_disconnected("was unplugged (the USB device is gone)");
  if (status == DeviceStatus::error) {
    ++state_.transport_errors;
    state_.faults |= kDeviceFaultTransfer;
  }
  return status;
}

}  // namespace falconry::devices
