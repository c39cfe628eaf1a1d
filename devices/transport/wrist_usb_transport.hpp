// The USB transport to the wrist motor controller: a vendor-class device with
// bulk endpoints 0x01 (out) and 0x81 (in), docs/wrist-protocol.md. Same
// asynchronous pipe as the Falcon's.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "devices/transport/byte_stream.hpp"
#include "devices/transport/usb_bulk_pipe.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace falconry::devices {

// pid.codes' test id, for prototypes; a board that ships gets its own
inline constexpr std::uint16_t kWristVendorId = 0x1209;
inline constexpr std::uint16_t kWristProductId = 0x0001;

class WristUsbTransport final : public ByteStream {
 public:
  static std::unique_ptr<WristUsbTransport> open(const std::string& serial, Status& status,
                                                 std::uint16_t vendor = kWristVendorId,
                                                 std::uint16_t product = kWristProductId);
  ~WristUsbTransport() override;
  WristUsbTransport(const WristUsbTransport&) = delete;
  WristUsbTransport& operator=(const WristUsbTransport&) = delete;

  std::string describe() const override { return "wrist controller " + serial_; }
  IoResult write(std::span<const std::uint8_t> bytes) override { return pipe_->write(bytes); }
  IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override {
    return pipe_->read(buffer, timeout);
  }

 private:
  WristUsbTransport(libusb_context* ctx, libusb_device_handle* handle, std::string serial);

  libusb_context* ctx_;
  libusb_device_handle* handle_;
  std::string serial_;
  std::unique_ptr<UsbBulkPipe> pipe_;
};

}  // namespace falconry::devices
