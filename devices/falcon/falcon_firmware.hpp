// Firmware for the Falcon: reading the user's image file, the bootloader
// handshake that downloads it (needed at every power-up), and a probe that
// tells whether firmware is already running.
//
// The image is Novint's property and never ships with Falconry; the user names
// the file (--firmware FILE, or [falcon] firmware = "..." in the configuration).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "devices/transport/byte_stream.hpp"
#include "core/status.hpp"

namespace falconry::devices {

struct FirmwareImage {
  std::vector<std::uint8_t> bytes;
  std::string source;  // where it came from, for messages
};

// Reads the image; the error says where to get one when the file is missing.
Status read_firmware_file(const std::filesystem::path& path, FirmwareImage& out);

// Where to get the firmware, for every message that needs to say it.
extern const char* const kFirmwareAdvice;

// Serial settings of the handshake (Novint's driver, as read in libnifalcon).
inline constexpr int kBootloaderBaud = 9600;
inline constexpr int kImageBaud = 140000;
inline constexpr int kRuntimeBaud = 1456312;
inline constexpr int kHandshakeLatencyMs = 16;
inline constexpr int kRuntimeLatencyMs = 1;
inline constexpr std::size_t kImageChunkBytes = 62;

struct HandshakeOptions {
  int wake_attempts = 100;  // step 3 sends, as libnifalcon; the bootloader is reset every fifth
  int load_attempts = 3;    // the whole sequence again after a failed sync, echo or boot
  std::chrono::microseconds reply_timeout{std::chrono::milliseconds(50)};
  std::chrono::microseconds echo_timeout{std::chrono::milliseconds(200)};  // per 62-byte chunk
};

// The seven steps of DESIGN.md, numbered as there, plus the first runtime
// exchange that proves the image runs.
enum class HandshakeStep : std::uint8_t {
  purge = 1,
  bootloader_serial = 2,
  wake = 3,
  image_baud = 4,
  sync = 5,
  image = 6,
  runtime_settings = 7,
  first_packet = 8,
};

const char* describe(HandshakeStep step);

// Runs the handshake; on failure the message names the step, shows what came
// back, and says what to do.
Status download_firmware(FalconTransport& transport, std::span<const std::uint8_t> image,
                         const HandshakeOptions& options = HandshakeOptions{});

// Switches to runtime settings and sends one zero-force packet: true when a
// well-formed report comes back, i.e. firmware is running.
bool firmware_running(FalconTransport& transport,
                      std::chrono::microseconds timeout = std::chrono::milliseconds(100));

// "0A 44 2C 0D", for messages
std::string hex_bytes(std::span<const std::uint8_t> bytes, std::size_t max_bytes = 24);

}  // namespace falconry::devices
