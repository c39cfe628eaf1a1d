#include "devices/wrist/wrist_protocol.hpp"

#include <algorithm>

namespace falconry::devices {

namespace {

constexpr std::uint8_t kMagic0 = 'F';
constexpr std::uint8_t kMagic1 = 'W';
constexpr std::size_t kHeader = 6;  // magic, version, type, seq

// little-endian field writer and reader over a frame
struct Writer {
  WristFrame f;
  void u8(std::uint8_t v) { f.bytes[f.size++] = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void header(WristFrameType type, std::uint16_t seq) {
    u8(kMagic0);
    u8(kMagic1);
    u8(kWristProtocolVersion);
    u8(static_cast<std::uint8_t>(type));
    u16(seq);
  }
  WristFrame finish() {
    u16(crc16_ccitt(std::span(f.bytes).first(f.size)));
    return f;
  }
};

struct Reader {
  const WristFrame& f;
  std::size_t at = 4;
  std::uint8_t u8() { return f.bytes[at++]; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16);
  }
};

bool valid(const WristFrame& f, WristFrameType type) {
  if (f.size != wrist_frame_size(static_cast<std::uint8_t>(type)) || f.size < kHeader + 2) return false;
  if (f.bytes[0] != kMagic0 || f.bytes[1] != kMagic1 || f.bytes[2] != kWristProtocolVersion) return false;
  if (f.bytes[3] != static_cast<std::uint8_t>(type)) return false;
  const std::uint16_t crc = static_cast<std::uint16_t>(f.bytes[f.size - 2] | (f.bytes[f.size - 1] << 8));
  return crc == crc16_ccitt(std::span(f.bytes).first(f.size - 2));
}

}  // namespace

std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    }
  }
  return crc;
}

std::size_t wrist_frame_size(std::uint8_t type) {
  switch (static_cast<WristFrameType>(type)) {
    case WristFrameType::hello: return kHeader + 4 + 2;
    case WristFrameType::command: return kHeader + 1 + 6 + 2;
    case WristFrameType::hello_reply: return kHeader + 1 + 1 + 4 + 2 + 4 + 2;
    case WristFrameType::state: return kHeader + 2 + 4 + 12 + 6 + 2 + 2;
  }
  return 0;
}

WristFrame encode(const WristHello& h) {
  Writer w;
  w.header(WristFrameType::hello, h.seq);
  w.u16(h.watchdog_ms);
  w.u16(h.rate_hz);
  return w.finish();
}

WristFrame encode(const WristHelloReply& h) {
  Writer w;
  w.header(WristFrameType::hello_reply, h.seq);
  w.u8(h.version);
  w.u8(h.joints);
  w.u32(h.counts_per_motor_rev);
  w.u16(h.max_current_mA);
  w.u32(h.firmware_id);
  return w.finish();
}

WristFrame encode(const WristCommandFrame& c) {
  Writer w;
  w.header(WristFrameType::command, c.seq);
  w.u8(static_cast<std::uint8_t>((c.enable ? 0x01 : 0) | (c.clear_faults ? 0x02 : 0)));
  for (auto i : c.current_mA) w.u16(static_cast<std::uint16_t>(i));
  return w.finish();
}

WristFrame encode(const WristStateFrame& s) {
  Writer w;
  w.header(WristFrameType::state, s.seq);
  w.u16(s.ack_seq);
  w.u32(s.device_time_us);
  for (auto e : s.encoder) w.u32(static_cast<std::uint32_t>(e));
  for (auto i : s.current_mA) w.u16(static_cast<std::uint16_t>(i));
  w.u16(s.faults);
  return w.finish();
}

std::optional<WristHello> decode_hello(const WristFrame& f) {
  if (!valid(f, WristFrameType::hello)) return std::nullopt;
  Reader r{f};
  WristHello h;
  h.seq = r.u16();
  h.watchdog_ms = r.u16();
  h.rate_hz = r.u16();
  return h;
}

std::optional<WristHelloReply> decode_hello_reply(const WristFrame& f) {
  if (!valid(f, WristFrameType::hello_reply)) return std::nullopt;
  Reader r{f};
  WristHelloReply h;
  h.seq = r.u16();
  h.version = r.u8();
  h.joints = r.u8();
  h.counts_per_motor_rev = r.u32();
  h.max_current_mA = r.u16();
  h.firmware_id = r.u32();
  return h;
}

std::optional<WristCommandFrame> decode_command(const WristFrame& f) {
  if (!valid(f, WristFrameType::command)) return std::nullopt;
  Reader r{f};
  WristCommandFrame c;
  c.seq = r.u16();
  const std::uint8_t flags = r.u8();
  if (flags & ~0x03) return std::nullopt;
  c.enable = flags & 0x01;
  c.clear_faults = flags & 0x02;
  for (auto& i : c.current_mA) i = static_cast<std::int16_t>(r.u16());
  return c;
}

std::optional<WristStateFrame> decode_state(const WristFrame& f) {
  if (!valid(f, WristFrameType::state)) return std::nullopt;
  Reader r{f};
  WristStateFrame s;
  s.seq = r.u16();
  s.ack_seq = r.u16();
  s.device_time_us = r.u32();
  for (auto& e : s.encoder) e = static_cast<std::int32_t>(r.u32());
  for (auto& i : s.current_mA) i = static_cast<std::int16_t>(r.u16());
  s.faults = r.u16();
  return s;
}

WristFrameParser::Verdict WristFrameParser::check() {
  if (buf_[0] != kMagic0) return Verdict::bad;
  if (size_ < 2) return Verdict::need_more;
  if (buf_[1] != kMagic1) return Verdict::bad;
  if (size_ < 4) return Verdict::need_more;
  if (buf_[2] != kWristProtocolVersion) {
    foreign_version_ = buf_[2];
    return Verdict::bad;
  }
  const std::size_t want = wrist_frame_size(buf_[3]);
  if (want == 0) return Verdict::bad;
  if (size_ < want) return Verdict::need_more;
  want_ = want;
  const std::uint16_t crc = static_cast<std::uint16_t>(buf_[want - 2] | (buf_[want - 1] << 8));
  if (crc != crc16_ccitt(std::span(buf_).first(want - 2))) {
    ++crc_errors_;
    return Verdict::bad;
  }
  return Verdict::frame;
}

void WristFrameParser::drop_one() {
  std::copy(buf_.begin() + 1, buf_.begin() + static_cast<std::ptrdiff_t>(size_), buf_.begin());
  --size_;
  ++discarded_;
}

}  // namespace falconry::devices
