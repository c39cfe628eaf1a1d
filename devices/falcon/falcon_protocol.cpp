#include "devices/falcon/falcon_protocol.hpp"

#include <algorithm>

namespace falconry::devices {

namespace {

constexpr std::uint8_t kStart = '<';
constexpr std::uint8_t kEnd = '>';
constexpr std::uint8_t kNibbleBase = 0x41;  // 'A'
constexpr std::uint8_t kCommandFlagsMask = kHomingModeBit | kLedGreen | kLedBlue | kLedRed;
constexpr std::uint8_t kReportFlagsMask = kButtonsMask | 0x70;

bool is_nibble(std::uint8_t byte) { return byte >= kNibbleBase && byte <= kNibbleBase + 0x0F; }

FalconPacket frame_with(const std::array<std::int16_t, 3>& values, std::uint8_t flags) {
  FalconPacket p{};
  p[0] = kStart;
  for (int v = 0; v < 3; ++v) {
    const auto bits = static_cast<std::uint16_t>(values[v]);
    for (int n = 0; n < 4; ++n) {
      p[1 + 4 * v + n] = static_cast<std::uint8_t>(kNibbleBase + ((bits >> (4 * n)) & 0x0F));
    }
  }
  p[13] = static_cast<std::uint8_t>(kNibbleBase + flags);
  p[14] = kNibbleBase;
  p[15] = kEnd;
  return p;
}

std::array<std::int16_t, 3> values_of(std::span<const std::uint8_t, kFalconPacketSize> p) {
  std::array<std::int16_t, 3> values{};
  for (int v = 0; v < 3; ++v) {
    std::uint16_t bits = 0;
    for (int n = 0; n < 4; ++n) bits |= static_cast<std::uint16_t>((p[1 + 4 * v + n] - kNibbleBase) << (4 * n));
    values[v] = static_cast<std::int16_t>(bits);
  }
  return values;
}

bool well_formed(std::span<const std::uint8_t, kFalconPacketSize> p, std::uint8_t flags_mask) {
  if (p[0] != kStart || p[15] != kEnd || p[14] != kNibbleBase) return false;
  if (!std::all_of(p.begin() + 1, p.begin() + 13, is_nibble)) return false;
  return p[13] >= kNibbleBase && ((p[13] - kNibbleBase) & ~flags_mask) == 0;
}

}  // namespace

FalconPacket encode_command(const FalconCommand& command) {
  const std::uint8_t flags = static_cast<std::uint8_t>((command.leds & (kLedGreen | kLedBlue | kLedRed)) |
                                                       (command.homing ? kHomingModeBit : 0));
  return frame_with(command.motor, flags);
}

FalconPacket encode_report(const FalconReport& report) {
  std::uint8_t flags = report.buttons & kButtonsMask;
  for (int i = 0; i < 3; ++i) {
    if (report.homed[i]) flags |= kHomedBit[i];
  }
  return frame_with(report.encoder, flags);
}

bool is_command_frame(std::span<const std::uint8_t, kFalconPacketSize> bytes) {
  return well_formed(bytes, kCommandFlagsMask);
}

bool is_report_frame(std::span<const std::uint8_t, kFalconPacketSize> bytes) {
  return well_formed(bytes, kReportFlagsMask);
}

std::optional<FalconCommand> decode_command(std::span<const std::uint8_t, kFalconPacketSize> bytes) {
  if (!is_command_frame(bytes)) return std::nullopt;
  FalconCommand c;
  c.motor = values_of(bytes);
  const std::uint8_t flags = bytes[13] - kNibbleBase;
  c.leds = flags & (kLedGreen | kLedBlue | kLedRed);
  c.homing = (flags & kHomingModeBit) != 0;
  return c;
}

std::optional<FalconReport> decode_report(std::span<const std::uint8_t, kFalconPacketSize> bytes) {
  if (!is_report_frame(bytes)) return std::nullopt;
  FalconReport r;
  r.encoder = values_of(bytes);
  const std::uint8_t flags = bytes[13] - kNibbleBase;
  r.buttons = flags & kButtonsMask;
  for (int i = 0; i < 3; ++i) r.homed[i] = (flags & kHomedBit[i]) != 0;
  return r;
}

bool FalconFrameParser::push(std::uint8_t byte) {
  if (size_ == 0) {
    if (byte == kStart) {
      frame_[size_++] = byte;
    } else {
      ++discarded_;
    }
    return false;
  }
  frame_[size_++] = byte;
  // a body byte that can never be in a frame (e.g. a '<') breaks it early
  const bool body_ok = size_ == kFalconPacketSize || byte >= kNibbleBase;
  if (!body_ok) {
    resync();
    return false;
  }
  if (size_ < kFalconPacketSize) return false;
  if (valid_(frame_)) {
    size_ = 0;
    ++frames_;
    return true;
  }
  resync();
  return false;
}

// Drop the current start byte and continue from the next '<' already buffered.
void FalconFrameParser::resync() {
  ++resyncs_;
  const auto next = std::find(frame_.begin() + 1, frame_.begin() + size_, kStart);
  const auto keep = static_cast<std::size_t>(frame_.begin() + size_ - next);
  discarded_ += size_ - keep;
  std::copy(next, frame_.begin() + size_, frame_.begin());
  // every earlier body byte passed the early check, so what is kept is a
  // well-formed prefix (in practice a lone '<')
  size_ = keep;
}

}  // namespace falconry::devices
