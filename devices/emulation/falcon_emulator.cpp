#include "devices/emulation/falcon_emulator.hpp"

#include <algorithm>
#include <cmath>

#include "devices/falcon/falcon_firmware.hpp"

namespace falconry::devices {

namespace {
constexpr std::array<std::uint8_t, 3> kWake = {0x0A, 0x43, 0x0D};
constexpr std::array<std::uint8_t, 4> kWakeReply = {0x0A, 0x44, 0x2C, 0x0D};

// a UART only understands the host at the rate it runs at; FTDI rounds the
// rate, so accept a few percent
bool at_baud(int actual, int wanted) { return std::abs(actual - wanted) <= wanted / 30; }
}  // namespace

FalconEmulator::FalconEmulator(const FalconModel& model, Clock& clock, const EmulatorOptions& options)
    : model_(model),
      clock_(clock),
      options_(options),
      mechanism_(model, options.mechanism, device_to_mechanism(model, options.start_device_m)),
      rng_(options.seed),
      parser_(is_command_frame) {
  // at power-up the counters read zero wherever the arms are
  encoder_reference_rad_ = mechanism_.theta_rad();
  theta_at_last_command_ = mechanism_.theta_rad();
  simulated_until_ = clock_.now();
  if (options_.firmware_preloaded) {
    mode_ = Mode::runtime;
    image_bytes_ = 1;
  }
}

std::array<std::int16_t, 3> FalconEmulator::encoder_counts() const {
  std::array<std::int16_t, 3> counts{};
  for (int i = 0; i < 3; ++i) {
    const double c = std::floor((mechanism_.theta_rad()[i] - encoder_reference_rad_[i]) / model_.rad_per_count());
    // the firmware's counters are 16 bits and wrap
    counts[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(static_cast<long>(c) & 0xFFFF));
  }
  return counts;
}

Status FalconEmulator::control(ControlRequest request, const char* what) {
  if (faults_.unplugged) return Status::error(std::string(what) + ": device unplugged (LIBUSB_ERROR_NO_DEVICE)");
  const int n = ++control_calls_[static_cast<std::size_t>(request)];
  if (request == faults_.failing_request && n == faults_.occurrence) {
    return Status::error(std::string(what) + ": LIBUSB_ERROR_PIPE (injected)");
  }
  return Status::ok();
}

Status FalconEmulator::purge() {
  if (Status s = control(ControlRequest::purge, "purge"); !s) return s;
  to_host_.clear();
  parser_.reset();
  return Status::ok();
}

Status FalconEmulator::set_latency_timer_ms(int ms) {
  if (ms < 1 || ms > 255) return Status::error("latency timer must be 1-255 ms");
  return control(ControlRequest::latency_timer, "set latency timer");
}

Status FalconEmulator::set_baud_rate(int baud) {
  if (Status s = control(ControlRequest::baud_rate, "set baud rate"); !s) return s;
  baud_ = baud;
  // after the image, switching to the runtime rate lets the firmware boot
  if (mode_ == Mode::loading && at_baud(baud, kRuntimeBaud) && image_bytes_ > 0 && !faults_.image_does_not_boot) {
    mode_ = Mode::runtime;
    parser_.reset();
    last_command_time_ = clock_.now();
  }
  return Status::ok();
}

Status FalconEmulator::set_line_8n1_no_flow_control() { return control(ControlRequest::line, "set line properties"); }

Status FalconEmulator::set_dtr(bool high) {
  if (Status s = control(ControlRequest::dtr, "set DTR"); !s) return s;
  if (high && !dtr_) {
    // the rising edge resets the microcontroller into its bootloader
    mode_ = Mode::bootloader;
    awake_ = false;
    reset_time_ = clock_.now();
    wake_window_ = {};
    image_bytes_ = 0;
    homed_ = {};
    torque_on_ = false;
    applied_torque_.setZero();
    encoder_reference_rad_ = mechanism_.theta_rad();
  }
  dtr_ = high;
  return Status::ok();
}

Status FalconEmulator::set_rts(bool) { return control(ControlRequest::rts, "set RTS"); }

void FalconEmulator::lose_power() {
  mode_ = Mode::bootloader;
  awake_ = false;
  image_bytes_ = 0;
  homed_ = {};
  torque_on_ = false;
  applied_torque_.setZero();
  to_host_.clear();
}

void FalconEmulator::advance_to(Nanos now) {
  if (now <= simulated_until_) return;
  Nanos t = simulated_until_;
  // torque holds while the host polls; after the watchdog it drops to zero
  const Nanos cutoff = last_command_time_ + options_.torque_watchdog;
  const bool runtime = mode_ == Mode::runtime && !faults_.stalled;
  if (runtime && torque_on_ && t < cutoff) {
    const Nanos until = std::min(now, cutoff);
    mechanism_.advance(t, until - t, applied_torque_, actor_);
    t = until;
  }
  if (t < now) {
    torque_on_ = false;
    mechanism_.advance(t, now - t, Vec3::Zero(), actor_);
  }
  simulated_until_ = now;
}

void FalconEmulator::on_command(const FalconCommand& command, Nanos now) {
  advance_to(now);
  const Vec3 theta_before = theta_at_last_command_;
  const Vec3& theta = mechanism_.theta_rad();
  theta_at_last_command_ = theta;
  ++commands_;
  // homing: in homing mode an axis that passes its index resets its counter there
  if (last_command_.homing || command.homing) {
    const double index = model_.arm_angle_at_index_rad();
    for (int i = 0; i < 3; ++i) {
      const bool crossed = (theta_before[i] - index) * (theta[i] - index) <= 0.0 && theta_before[i] != theta[i];
      if (crossed && !homed_[i] && i != faults_.never_homes_axis) {
        homed_[i] = true;
        encoder_reference_rad_[i] = index;
      }
    }
  }
  last_command_ = command;
  last_command_time_ = now;
  for (int i = 0; i < 3; ++i) applied_torque_[i] = torque_from_command_Nm(command.motor[i]);
  torque_on_ = true;

  FalconReport report;
  report.encoder = encoder_counts();
  for (int i = 0; i < 3; ++i) {
    report.encoder[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(
        static_cast<std::uint16_t>(report.encoder[static_cast<std::size_t>(i)] + faults_.encoder_offset[static_cast<std::size_t>(i)]));
  }
  if (faults_.frozen_axis >= 0 && faults_.frozen_axis < 3) {
    const auto a = static_cast<std::size_t>(faults_.frozen_axis);
    if (!frozen_) frozen_count_ = report.encoder[a];
    frozen_ = true;
    report.encoder[a] = frozen_count_;
  } else {
    frozen_ = false;
  }
  report.buttons = buttons_.load(std::memory_order_relaxed);
  report.homed = homed_;
  if (faults_.reply_loss_probability > 0.0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < faults_.reply_loss_probability) {
    return;
  }
  const Nanos ready = now + options_.reply_latency;
  if (faults_.garbage_probability > 0.0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < faults_.garbage_probability) {
    const int n = std::uniform_int_distribution<int>(1, 20)(rng_);
    for (int k = 0; k < n; ++k) to_host_.push(static_cast<std::uint8_t>(rng_() & 0xFF), ready);
  }
  FalconPacket bytes = encode_report(report);
  if (faults_.bit_flip_probability > 0.0) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::uint8_t& b : bytes)
      if (u(rng_) < faults_.bit_flip_probability) b = static_cast<std::uint8_t>(b ^ (1u << (rng_() % 8)));
  }
  to_host_.push_all(bytes, ready);
}

void FalconEmulator::on_byte(std::uint8_t byte, Nanos now) {
  switch (mode_) {
    case Mode::bootloader:
      if (!awake_) {
        if (!dtr_ || !at_baud(baud_, kBootloaderBaud) || now < reset_time_ + options_.bootloader_delay) return;
        wake_window_ = {wake_window_[1], wake_window_[2], byte};
        if (wake_window_ == kWake && !faults_.silent_bootloader) {
          awake_ = true;
          if (options_.wake_reply_leading_zero) to_host_.push(0x00, now);
          to_host_.push_all(kWakeReply, now);
        }
        return;
      }
      // awake: DTR low at the image rate, then 41 starts the download
      if (!dtr_ && at_baud(baud_, kImageBaud) && byte == 0x41) {
        to_host_.push(faults_.wrong_sync_echo ? 0x3F : 0x41, now);
        if (!faults_.wrong_sync_echo) mode_ = Mode::loading;
      }
      return;
    case Mode::loading:
      if (!at_baud(baud_, kImageBaud)) return;
      if (static_cast<long>(image_bytes_) == faults_.corrupt_echo_at) {
        to_host_.push(static_cast<std::uint8_t>(byte ^ 0x5A), now);
        if (faults_.corrupt_echo_once) faults_.corrupt_echo_at = -1;
      } else {
        to_host_.push(byte, now);
      }
      ++image_bytes_;
      return;
    case Mode::runtime:
      return;  // runtime bytes go through the frame parser
  }
}

IoResult FalconEmulator::write(std::span<const std::uint8_t> bytes) {
  if (faults_.unplugged) return {IoStatus::disconnected, 0};
  if (faults_.failing_writes > 0) {
    --faults_.failing_writes;
    return {IoStatus::error, 0};
  }
  const Nanos now = clock_.now();
  if (faults_.powered_off) lose_power();
  if (faults_.stalled || faults_.powered_off) {
    advance_to(now);
    return {IoStatus::ok, bytes.size()};
  }
  if (mode_ == Mode::runtime) {
    if (!at_baud(baud_, kRuntimeBaud)) {
      advance_to(now);
      return {IoStatus::ok, bytes.size()};
    }
    parser_.feed(bytes, [&](const FalconPacket& frame) {
      if (auto command = decode_command(frame)) on_command(*command, now);
    });
    advance_to(now);
  } else {
    advance_to(now);
    for (std::uint8_t b : bytes) on_byte(b, now);
  }
  return {IoStatus::ok, bytes.size()};
}

IoResult FalconEmulator::read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) {
  if (faults_.unplugged) return {IoStatus::disconnected, 0};
  if (faults_.powered_off) lose_power();
  const std::size_t limit = faults_.short_read_max > 0 ? faults_.short_read_max : buffer.size();
  const std::size_t n = emulated_read(to_host_, clock_, buffer, timeout, limit, [this](Nanos t) { advance_to(t); });
  return {IoStatus::ok, n};
}

}  // namespace falconry::devices
