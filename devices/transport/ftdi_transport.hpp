// The USB transport to a real Falcon (FTDI FT232R, 0403:CB48).
//
// libftdi1 does what it is good at: finding the device by vendor, product and
// serial, and the FTDI vendor requests (baud-rate divisors, line settings,
// DTR/RTS, latency timer, purge). Data goes through libusb-1.0 asynchronous
// bulk transfers on the same handle: two IN transfers are always queued, so a
// report is taken off the bus as soon as the FTDI chip releases it (latency
// timer 1 ms), and a write only submits a transfer. A tick therefore never
// waits on the bus, which is what keeps the loop at 1 kHz; libftdi's own
// synchronous read would block a tick for up to a latency period.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "devices/transport/byte_stream.hpp"
#include "devices/transport/usb_bulk_pipe.hpp"

struct ftdi_context;

namespace falconry::devices {

inline constexpr std::uint16_t kFalconVendorId = 0x0403;
inline constexpr std::uint16_t kFalconProductId = 0xCB48;

struct FalconUsbDevice {
  int bus = 0;
  int address = 0;
  std::string serial;      // empty when the device could not be opened
  bool accessible = false;
  std::string problem;     // why it cannot be opened, and what to do
};

// Every Falcon on the USB bus; `error` is set when USB itself is unavailable.
std::vector<FalconUsbDevice> list_falcons(std::string& error);

// The advice for a permission error, shared by every message that needs it.
extern const char* const kUdevAdvice;

class FtdiTransport final : public FalconTransport {
 public:
  // Opens the Falcon with this serial number (empty: the first one found).
  static std::unique_ptr<FtdiTransport> open(const std::string& serial, Status& status);
  ~FtdiTransport() override;
  FtdiTransport(const FtdiTransport&) = delete;
  FtdiTransport& operator=(const FtdiTransport&) = delete;

  std::string describe() const override { return "Falcon " + serial_; }
  Status purge() override;
  Status set_latency_timer_ms(int ms) override;
  Status set_baud_rate(int baud) override;
  Status set_line_8n1_no_flow_control() override;
  Status set_dtr(bool high) override;
  Status set_rts(bool high) override;
  IoResult write(std::span<const std::uint8_t> bytes) override { return pipe_->write(bytes); }
  IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override {
    return pipe_->read(buffer, timeout);
  }

 private:
  FtdiTransport(ftdi_context* ftdi, std::string serial);
  Status check(int rc, const char* what);

  ftdi_context* ftdi_;
  std::string serial_;
  std::unique_ptr<UsbBulkPipe> pipe_;
};

}  // namespace falconry::devices
