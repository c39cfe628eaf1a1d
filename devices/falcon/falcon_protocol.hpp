// The Falcon's runtime packets (16 bytes each way) and a stream parser.
// Pure: no I/O, no clocks, no allocation.
//
// Layout, both directions: byte 0 '<', byte 15 '>'. Bytes 1-12 hold three int16
// values (motor commands out, encoder counts in), each as four nibbles, least
// significant first, every nibble sent as nibble + 0x41. Byte 13 carries flags
// plus 0x41. Byte 14 is unused and sent as 'A'.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace falconry::devices {

inline constexpr std::size_t kFalconPacketSize = 16;
using FalconPacket = std::array<std::uint8_t, kFalconPacketSize>;

// byte 13, host -> device
inline constexpr std::uint8_t kHomingModeBit = 0x01;
inline constexpr std::uint8_t kLedGreen = 0x02;
inline constexpr std::uint8_t kLedBlue = 0x04;
inline constexpr std::uint8_t kLedRed = 0x08;

// byte 13, device -> host (after subtracting 0x41)
inline constexpr std::uint8_t kButtonsMask = 0x0F;
inline constexpr std::uint8_t kHomedBit[3] = {0x10, 0x20, 0x40};

struct FalconCommand {
  std::array<std::int16_t, 3> motor{};
  std::uint8_t leds = 0;  // kLedGreen | kLedBlue | kLedRed
  bool homing = false;

  bool operator==(const FalconCommand&) const = default;
};

struct FalconReport {
  std::array<std::int16_t, 3> encoder{};
  std::uint8_t buttons = 0;  // four grip buttons, bit per button
  std::array<bool, 3> homed{};

  bool all_homed() const { return homed[0] && homed[1] && homed[2]; }
  bool operator==(const FalconReport&) const = default;
};

FalconPacket encode_command(const FalconCommand& command);
FalconPacket encode_report(const FalconReport& report);

// nullopt when the bytes are not a well-formed packet of that direction
std::optional<FalconCommand> decode_command(std::span<const std::uint8_t, kFalconPacketSize> bytes);
std::optional<FalconReport> decode_report(std::span<const std::uint8_t, kFalconPacketSize> bytes);

bool is_command_frame(std::span<const std::uint8_t, kFalconPacketSize> bytes);
bool is_report_frame(std::span<const std::uint8_t, kFalconPacketSize> bytes);

// Cuts a byte stream into well-formed frames: survives garbage before, between
// and inside frames, frames split across reads, and partial reads. A broken
// frame is dropped and the search restarts at the next '<' after its start.
class FalconFrameParser {
 public:
  using Validator = bool (*)(std::span<const std::uint8_t, kFalconPacketSize>);

  explicit FalconFrameParser(Validator valid) : valid_(valid) {}

  // Calls on_frame(const FalconPacket&) for each complete frame, in order.
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    for (std::uint8_t byte : bytes) {
      if (push(byte)) on_frame(static_cast<const FalconPacket&>(frame_));
    }
  }

  void reset() { size_ = 0; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t discarded_bytes() const { return discarded_; }
  std::uint64_t resyncs() const { return resyncs_; }

 private:
  bool push(std::uint8_t byte);
  void resync();

  Validator valid_;
  FalconPacket frame_{};
  std::size_t size_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t discarded_ = 0;
  std::uint64_t resyncs_ = 0;
};

}  // namespace falconry::devices
