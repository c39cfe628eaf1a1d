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
    : model_(model), transport_(transport), options_(options), parser_(is_report_frame) {}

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
  last_heard_.reset();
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
      return Status::error("homing: " + transport_.describe() +
                           " stopped answering. Check the USB cable and the power supply, then start again");
    }
    p.homed = state_.homed;
    p.elapsed = now - start;
    const int homed = int(p.homed[0]) + int(p.homed[1]) + int(p.homed[2]);
    if (progress && now >= next_progress) {
      progress(p);
      next_progress += options.progress_interval;
    }
    if (homed == 3) break;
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
  last_heard_.reset();
  return Status::ok();
}

void FalconDriver::deactivate() {
  if (state_.phase == FalconPhase::active) state_.phase = FalconPhase::homed;
  write(Vec3::Zero());
}

void FalconDriver::mark_disconnected() {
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
    mark_disconnected();
    return DeviceStatus::disconnected;
  }
  const bool failed = io == IoStatus::error;
  state_.discarded_bytes = parser_.discarded_bytes();

  if (!fresh) {
    // silence counts from the last report, or from the first read after a pause
    if (!last_heard_) last_heard_ = now;
    if (now - *last_heard_ > options_.reply_timeout) {
      mark_disconnected();
      return DeviceStatus::disconnected;
    }
    return failed ? DeviceStatus::error : DeviceStatus::ok;
  }
  ++state_.reports;
  state_.last_report_time = now;
  last_heard_ = now;
  state_.encoder = newest.encoder;
  state_.buttons = newest.buttons;
  state_.homed = newest.homed;
  if (state_.phase == FalconPhase::homed || state_.phase == FalconPhase::active) update_pose(now);
  return failed ? DeviceStatus::error : DeviceStatus::ok;
}

void FalconDriver::update_pose(Nanos now) {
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
  if (have_last_pose_ && now > last_pose_time_) {
    const double dt = to_seconds(now - last_pose_time_);
    const double alpha = low_pass_factor(dt, options_.velocity_cutoff_hz);
    state_.velocity_m_s += alpha * ((state_.position_m - previous) / dt - state_.velocity_m_s);
  } else {
    state_.velocity_m_s.setZero();
  }
  last_pose_time_ = now;
  have_last_pose_ = true;
}

DeviceStatus FalconDriver::write(const Vec3& force_N) {
  if (!force_N.allFinite()) return write(MotorCommands{}, Vec3::Zero(), Vec3::Zero());
  const Vec3 torque = joint_torques_Nm(state_.dx_dtheta, device_vector_to_mechanism(force_N));
  const MotorCommands commands = motor_commands(torque);
  return write(commands, commands.scale * torque, commands.scale * force_N);
}

DeviceStatus FalconDriver::write(const MotorCommands& commands, const Vec3& torque_Nm, const Vec3& force_N) {
  if (state_.phase == FalconPhase::disconnected) return DeviceStatus::disconnected;
  FalconCommand command;
  command.leds = state_.leds;
  command.homing = homing_;
  const bool render = state_.phase == FalconPhase::active && state_.position_valid;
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

DeviceStatus FalconDriver::send(const FalconCommand& command) {
  const FalconPacket packet = encode_command(command);
  const DeviceStatus status = device_status(transport_.write(packet).status);
  if (status == DeviceStatus::disconnected) mark_disconnected();
  if (status == DeviceStatus::error) ++state_.transport_errors;
  return status;
}

}  // namespace falconry::devices
