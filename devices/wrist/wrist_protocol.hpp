// The wrist motor controller's protocol, version 1 (docs/wrist-protocol.md is
// the specification a firmware author builds from). Pure: no I/O, no clocks,
// no allocation.
//
// Every frame: 'F' 'W', version, type, sequence (uint16), a payload fixed by
// the type, and a CRC-16/CCITT-FALSE over all bytes before it. Little-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace falconry::devices {

inline constexpr std::uint8_t kWristProtocolVersion = 1;

enum class WristFrameType : std::uint8_t {
  hello = 0x01,        // host -> device: open a session, set the watchdog
  command = 0x02,      // host -> device: motor currents, every tick
  hello_reply = 0x81,  // device -> host: what the controller is
  state = 0x82,        // device -> host: encoders, currents, faults; one per command
};

// fault bits of a state frame
inline constexpr std::uint16_t kWristFaultWatchdog = 1 << 0;      // commands stopped: currents cut (latched)
inline constexpr std::uint16_t kWristFaultOvercurrent = 1 << 1;   // a motor exceeded its limit (latched)
inline constexpr std::uint16_t kWristFaultCrc = 1 << 2;           // a frame with a bad CRC arrived since the last state
inline constexpr std::uint16_t kWristFaultSequenceGap = 1 << 3;   // a command sequence number was skipped
inline constexpr std::uint16_t kWristFaultEncoder = 1 << 4;       // an encoder signal is implausible (latched)
inline constexpr std::uint16_t kWristFaultUndervoltage = 1 << 5;  // motor supply too low
inline constexpr std::uint16_t kWristFaultDisabled = 1 << 6;      // outputs off (not enabled, or a latched fault)
inline constexpr std::uint16_t kWristLatchedFaults = kWristFaultWatchdog | kWristFaultOvercurrent | kWristFaultEncoder;

struct WristHello {
  std::uint16_t seq = 0;
  std::uint16_t watchdog_ms = 5;
  std::uint16_t rate_hz = 1000;
  bool operator==(const WristHello&) const = default;
};

struct WristHelloReply {
  std::uint16_t seq = 0;  // echoes the hello's
  std::uint8_t version = kWristProtocolVersion;
  std::uint8_t joints = 3;
  std::uint32_t counts_per_motor_rev = 0;
  std::uint16_t max_current_mA = 0;
  std::uint32_t firmware_id = 0;
  bool operator==(const WristHelloReply&) const = default;
};

struct WristCommandFrame {
  std::uint16_t seq = 0;
  bool enable = false;
  bool clear_faults = false;
  std::array<std::int16_t, 3> current_mA{};
  bool operator==(const WristCommandFrame&) const = default;
};

struct WristStateFrame {
  std::uint16_t seq = 0;      // the device's own counter
  std::uint16_t ack_seq = 0;  // the last command it acted on
  std::uint32_t device_time_us = 0;
  std::array<std::int32_t, 3> encoder{};
  std::array<std::int16_t, 3> current_mA{};  // measured
  std::uint16_t faults = 0;
  bool operator==(const WristStateFrame&) const = default;
};

inline constexpr std::size_t kWristMaxFrame = 34;

// A frame's bytes.
struct WristFrame {
  std::array<std::uint8_t, kWristMaxFrame> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return std::span(bytes).first(size); }
  WristFrameType type() const { return static_cast<WristFrameType>(bytes[3]); }
};

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial 0xFFFF, no reflection, no final xor.
std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes);

// the size of a frame of this type (0: not a type of this version)
std::size_t wrist_frame_size(std::uint8_t type);

WristFrame encode(const WristHello& f);
WristFrame encode(const WristHelloReply& f);
WristFrame encode(const WristCommandFrame& f);
WristFrame encode(const WristStateFrame& f);

std::optional<WristHello> decode_hello(const WristFrame& f);
std::optional<WristHelloReply> decode_hello_reply(const WristFrame& f);
std::optional<WristCommandFrame> decode_command(const WristFrame& f);
std::optional<WristStateFrame> decode_state(const WristFrame& f);

// Cuts a byte stream into frames with a good CRC; survives garbage, split
// frames and corrupted bytes by restarting one byte after a bad start.
class WristFrameParser {
 public:
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    for (std::uint8_t b : bytes) {
      buf_[size_++] = b;
      while (size_ > 0) {
        const Verdict v = check();
        if (v == Verdict::need_more) break;
        if (v == Verdict::frame) {
          // the frame is its type's size; what follows it (bytes kept after
          // a bad start was dropped) may already hold the next frame
          WristFrame f;
          f.size = want_;
          std::copy(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(want_), f.bytes.begin());
          std::copy(buf_.begin() + static_cast<std::ptrdiff_t>(want_), buf_.begin() + static_cast<std::ptrdiff_t>(size_),
                    buf_.begin());
          size_ -= want_;
          ++frames_;
          on_frame(static_cast<const WristFrame&>(f));
          continue;
        }
        drop_one();
      }
    }
  }

  std::uint64_t frames() const { return frames_; }
  std::uint64_t crc_errors() const { return crc_errors_; }
  std::uint64_t discarded_bytes() const { return discarded_; }
  // a frame of another protocol version was seen (the controller needs other firmware)
  std::uint8_t foreign_version() const { return foreign_version_; }

 private:
  enum class Verdict : std::uint8_t { need_more, frame, bad };
  Verdict check();
  void drop_one();

  std::array<std::uint8_t, kWristMaxFrame> buf_{};
  std::size_t size_ = 0;
  std::size_t want_ = 0;  // the size of the frame check() found
  std::uint64_t frames_ = 0;
  std::uint64_t crc_errors_ = 0;
  std::uint64_t discarded_ = 0;
  std::uint8_t foreign_version_ = 0;
};

}  // namespace falconry::devices
