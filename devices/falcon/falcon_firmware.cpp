#include "devices/falcon/falcon_firmware.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "devices/falcon/falcon_protocol.hpp"

namespace falconry::devices {

const char* const kFirmwareAdvice =
    "The Falcon needs Novint's firmware image (about 8.5 kB, usually named nvent_firmware.bin) "
    "at every power-up; Falconry may not ship it. Copy it from a Novint Falcon driver "
    "installation or from libnifalcon's firmware/ folder, then pass --firmware FILE or set "
    "[falcon] firmware = \"FILE\" in the configuration. See docs/hardware.md.";

namespace {

// Novint's images are about 8.5 kB; anything far outside is not one.
constexpr std::uintmax_t kMinImageBytes = 64;
constexpr std::uintmax_t kMaxImageBytes = 64 * 1024;

constexpr std::array<std::uint8_t, 3> kWake = {0x0A, 0x43, 0x0D};
constexpr std::array<std::uint8_t, 4> kWakeReply = {0x0A, 0x44, 0x2C, 0x0D};
constexpr std::uint8_t kSync = 0x41;

std::string step_error(HandshakeStep step, const std::string& what, const std::string& advice) {
  return "firmware step " + std::to_string(static_cast<int>(step)) + " (" + describe(step) + "): " + what +
         ". " + advice;
}

constexpr const char* kReplugAdvice =
    "Unplug the Falcon's USB cable and its power supply, plug both back in, and run again; "
    "firmware loading is known to need a retry now and then";

// Reads until `want` bytes have arrived or a read times out with nothing new.
std::size_t read_exactly(FalconTransport& t, std::span<std::uint8_t> buf, std::chrono::microseconds timeout,
                         IoStatus& status) {
  std::size_t got = 0;
  status = IoStatus::ok;
  while (got < buf.size()) {
    const IoResult r = t.read(buf.subspan(got), timeout);
    if (r.status != IoStatus::ok) {
      status = r.status;
      break;
    }
    if (r.bytes == 0) break;
    got += r.bytes;
  }
  return got;
}

Status check_setup(HandshakeStep step, const Status& s) {
  if (s) return s;
  return Status::error(step_error(step, "the USB control request failed: " + s.message(),
                                  "Check the cable and that no other program has the Falcon open"));
}

// Runs the control requests of one step in order, stopping at the first failure.
template <class... Requests>
Status run_step(HandshakeStep step, Requests&&... requests) {
  Status s;
  ((s = requests()).is_ok() && ...);
  return check_setup(step, s);
}

// 0A 44 2C 0D, sometimes preceded by 00 or line noise from the reset
bool contains_wake_reply(std::span<const std::uint8_t> reply) {
  return std::search(reply.begin(), reply.end(), kWakeReply.begin(), kWakeReply.end()) != reply.end();
}

}  // namespace

const char* describe(HandshakeStep step) {
  switch (step) {
    case HandshakeStep::purge: return "purge buffers, latency timer 16 ms";
    case HandshakeStep::bootloader_serial: return "9600 baud 8N1, RTS low, DTR low then high";
    case HandshakeStep::wake: return "wake the bootloader: send 0A 43 0D, expect 0A 44 2C 0D";
    case HandshakeStep::image_baud: return "DTR low, 140000 baud";
    case HandshakeStep::sync: return "send 41, expect 41";
    case HandshakeStep::image: return "send the image in 62-byte chunks, each byte echoed";
    case HandshakeStep::runtime_settings: return "runtime settings: latency 1 ms, 1456312 baud, purge";
    case HandshakeStep::first_packet: return "first runtime packet";
  }
  return "unknown step";
}

std::string hex_bytes(std::span<const std::uint8_t> bytes, std::size_t max_bytes) {
  if (bytes.empty()) return "nothing";
  std::string out;
  char buf[4];
  for (std::size_t i = 0; i < bytes.size() && i < max_bytes; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", bytes[i]);
    if (!out.empty()) out += ' ';
    out += buf;
  }
  if (bytes.size() > max_bytes) out += " ... (" + std::to_string(bytes.size()) + " bytes)";
  return out;
}

Status read_firmware_file(const std::filesystem::path& path, FirmwareImage& out) {
  std::error_code ec;
  if (path.empty()) return Status::error(std::string("no firmware file was given. ") + kFirmwareAdvice);
  if (!std::filesystem::exists(path, ec)) {
    return Status::error("firmware file '" + path.string() + "' does not exist. " + kFirmwareAdvice);
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::error("firmware path '" + path.string() + "' is not a file. " + kFirmwareAdvice);
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size < kMinImageBytes || size > kMaxImageBytes) {
    return Status::error("firmware file '" + path.string() + "' has " + std::to_string(ec ? 0 : size) +
                         " bytes; a Falcon image has about 8500. " + kFirmwareAdvice);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status::error("cannot read firmware file '" + path.string() + "' (permissions?). " +
                         kFirmwareAdvice);
  }
  out.bytes.resize(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(out.bytes.data()), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    return Status::error("reading firmware file '" + path.string() + "' stopped early");
  }
  out.source = path.string();
  return Status::ok();
}

namespace {

// Steps 1-8 once. `retry` says whether a fresh attempt could help (the
// flaky parts: sync, echo, boot) or not (USB control failures, unplug).
Status download_once(FalconTransport& t, std::span<const std::uint8_t> image, const HandshakeOptions& options,
                     bool& retry) {
  retry = false;
  // steps 1-3: reset into the bootloader, then send the wake request until it
  // answers; reset again every few sends in case the reset itself was missed
  constexpr int kSendsPerReset = 5;
  std::array<std::uint8_t, 16> reply{};
  std::size_t reply_size = 0;
  bool woke = false;
  for (int send = 0; send < options.wake_attempts && !woke; ++send) {
    if (send % kSendsPerReset == 0) {
      if (Status s = run_step(HandshakeStep::purge, [&] { return t.purge(); },
                              [&] { return t.set_latency_timer_ms(kHandshakeLatencyMs); });
          !s) {
        return s;
      }
      if (Status s = run_step(
              HandshakeStep::bootloader_serial, [&] { return t.set_baud_rate(kBootloaderBaud); },
              [&] { return t.set_line_8n1_no_flow_control(); }, [&] { return t.set_rts(false); },
              [&] { return t.set_dtr(false); }, [&] { return t.set_dtr(true); });
          !s) {
        return s;
      }
    }
    if (t.write(kWake).status == IoStatus::disconnected) {
      return Status::error(step_error(HandshakeStep::wake, "the Falcon disconnected", kReplugAdvice));
    }
    // read until the answer is in, or the line stays quiet for a timeout
    reply_size = 0;
    while (!woke && reply_size < reply.size()) {
      const IoResult r = t.read(std::span(reply).subspan(reply_size), options.reply_timeout);
      if (r.status == IoStatus::disconnected) {
        return Status::error(step_error(HandshakeStep::wake, "the Falcon disconnected", kReplugAdvice));
      }
      if (r.bytes == 0) break;
      reply_size += r.bytes;
      woke = contains_wake_reply(std::span(reply).first(reply_size));
    }
  }
  if (!woke) {
    return Status::error(step_error(
        HandshakeStep::wake,
        "no answer 0A 44 2C 0D after " + std::to_string(options.wake_attempts) + " attempts; last reply: " +
            hex_bytes(std::span(reply).first(reply_size)),
        std::string(kReplugAdvice) + ". Check that the power supply is plugged in (the Falcon's LED lights)"));
  }

  // step 4
  if (Status s = run_step(HandshakeStep::image_baud, [&] { return t.set_dtr(false); },
                          [&] { return t.set_baud_rate(kImageBaud); });
      !s) {
    return s;
  }

  // step 5
  {
    const std::array<std::uint8_t, 1> sync = {kSync};
    if (t.write(sync).status != IoStatus::ok) {
      return Status::error(step_error(HandshakeStep::sync, "writing 41 failed", kReplugAdvice));
    }
    IoStatus st;
    const std::size_t n = read_exactly(t, std::span(reply).first(1), options.reply_timeout, st);
    if (st == IoStatus::disconnected) {
      return Status::error(step_error(HandshakeStep::sync, "the Falcon disconnected", kReplugAdvice));
    }
    if (n != 1 || reply[0] != kSync) {
      retry = true;
      return Status::error(step_error(HandshakeStep::sync,
                                      "expected 41, got " + hex_bytes(std::span(reply).first(n)), kReplugAdvice));
    }
  }

  // step 6
  std::array<std::uint8_t, kImageChunkBytes> echo{};
  for (std::size_t offset = 0; offset < image.size(); offset += kImageChunkBytes) {
    const auto chunk = image.subspan(offset, std::min(kImageChunkBytes, image.size() - offset));
    if (t.write(chunk).status != IoStatus::ok) {
      return Status::error(step_error(HandshakeStep::image,
                                      "writing bytes " + std::to_string(offset) + "+ failed", kReplugAdvice));
    }
    IoStatus st;
    const std::size_t n = read_exactly(t, std::span(echo).first(chunk.size()), options.echo_timeout, st);
    if (st == IoStatus::disconnected) {
      return Status::error(step_error(HandshakeStep::image,
                                      "the Falcon disconnected at byte " + std::to_string(offset), kReplugAdvice));
    }
    const auto bad = std::mismatch(chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n), echo.begin());
    retry = true;
    if (bad.first == chunk.begin() + static_cast<std::ptrdiff_t>(n) && n < chunk.size()) {
      return Status::error(step_error(HandshakeStep::image,
                                      "only " + std::to_string(offset + n) + " of " + std::to_string(image.size()) +
                                          " bytes were echoed before the Falcon went quiet",
                                      kReplugAdvice));
    }
    if (bad.first != chunk.begin() + static_cast<std::ptrdiff_t>(n)) {
      const auto i = static_cast<std::size_t>(bad.first - chunk.begin());
      return Status::error(step_error(
          HandshakeStep::image,
          "the echo differs from the image at byte " + std::to_string(offset + i) + " of " +
              std::to_string(image.size()) + ": sent " + hex_bytes(chunk.subspan(i), 8) + ", got back " +
              hex_bytes(std::span(echo).first(n).subspan(i), 8),
          kReplugAdvice));
    }
    retry = false;
  }

  // step 7
  if (Status s = run_step(HandshakeStep::runtime_settings, [&] { return t.set_latency_timer_ms(kRuntimeLatencyMs); },
                          [&] { return t.set_baud_rate(kRuntimeBaud); }, [&] { return t.purge(); });
      !s) {
    return s;
  }

  if (!firmware_running(t, options.reply_timeout * 4)) {
    retry = true;
    return Status::error(step_error(HandshakeStep::first_packet,
                                    "the image was accepted but the Falcon does not answer runtime packets",
                                    std::string("Is the file really a Falcon firmware image? ") + kFirmwareAdvice));
  }
  return Status::ok();
}

}  // namespace

Status download_firmware(FalconTransport& t, std::span<const std::uint8_t> image,
                         const HandshakeOptions& options) {
  if (image.empty()) return Status::error(std::string("the firmware image is empty. ") + kFirmwareAdvice);
  Status last;
  for (int attempt = 1; attempt <= options.load_attempts; ++attempt) {
    bool retry = false;
    last = download_once(t, image, options, retry);
    if (last || !retry) return last;
  }
  return Status::error(last.message() + " (" + std::to_string(options.load_attempts) + " attempts)");
}

bool firmware_running(FalconTransport& t, std::chrono::microseconds timeout) {
  if (!t.set_latency_timer_ms(kRuntimeLatencyMs) || !t.set_baud_rate(kRuntimeBaud) ||
      !t.set_line_8n1_no_flow_control() || !t.purge()) {
    return false;
  }
  const FalconPacket zero = encode_command(FalconCommand{});
  FalconFrameParser parser(is_report_frame);
  bool seen = false;
  std::array<std::uint8_t, 64> buf{};
  // two tries: the first packet after a purge may be lost
  for (int attempt = 0; attempt < 2 && !seen; ++attempt) {
    if (t.write(zero).status != IoStatus::ok) return false;
    while (!seen) {
      const IoResult r = t.read(buf, timeout);
      if (r.status != IoStatus::ok) return false;
      if (r.bytes == 0) break;
      parser.feed(std::span(buf).first(r.bytes), [&](const FalconPacket&) { seen = true; });
    }
  }
  return seen;
}

}  // namespace falconry::devices
