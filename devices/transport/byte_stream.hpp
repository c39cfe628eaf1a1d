// Byte pipes to devices. The Falcon's is implemented by the USB transport
// (ftdi_transport) and by the emulator (falcon_emulator), so every driver path
// runs against both; the wrist controller's likewise (wrist_usb_transport,
// wrist_emulator).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/status.hpp"

namespace falconry::devices {

enum class IoStatus : std::uint8_t {
  ok,
  disconnected,  // the device is gone (unplugged, or the handle died)
  error,         // a transfer failed; the device may still be there
};

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;
};

// A byte pipe to a device: what every transport, real or emulated, offers.
class ByteStream {
 public:
  virtual ~ByteStream() = default;

  // human-readable name for messages, e.g. "Falcon FTF3Y7AB"
  virtual std::string describe() const = 0;

  // --- data; real-time safe (no allocation, bounded time) ---
  // Queues bytes for the device.
  virtual IoResult write(std::span<const std::uint8_t> bytes) = 0;
  // Returns the data bytes that arrive within `timeout`; zero timeout returns
  // what is buffered now.
  virtual IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) = 0;
};

// What a stream holds now, in up to `reads` reads of `buffer`'s size, each
// handed to `use` as a span of bytes; a failed read is counted in `errors`.
// Returns disconnected at once when the device is gone, error when some read
// failed, else ok. Real-time: no waiting.
template <class Use>
IoStatus drain(ByteStream& stream, std::span<std::uint8_t> buffer, std::uint64_t& errors, Use&& use, int reads = 8) {
  IoStatus status = IoStatus::ok;
  for (int i = 0; i < reads; ++i) {
    const IoResult r = stream.read(buffer, std::chrono::microseconds(0));
    if (r.status == IoStatus::disconnected) return IoStatus::disconnected;
    if (r.status == IoStatus::error) {
      ++errors;
      status = IoStatus::error;
    }
    if (r.bytes == 0) break;
    use(std::span<const std::uint8_t>(buffer.first(r.bytes)));
  }
  return status;
}

// The Falcon's pipe adds the FTDI serial controls of the firmware handshake.
// read() never returns the FTDI modem-status bytes.
class FalconTransport : public ByteStream {
 public:
  // --- setup, not real-time ---
  virtual Status purge() = 0;  // drop everything buffered in both directions
  virtual Status set_latency_timer_ms(int ms) = 0;
  virtual Status set_baud_rate(int baud) = 0;
  virtual Status set_line_8n1_no_flow_control() = 0;
  virtual Status set_dtr(bool high) = 0;
  virtual Status set_rts(bool high) = 0;
};

}  // namespace falconry::devices
