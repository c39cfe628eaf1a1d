// Asynchronous libusb-1.0 bulk I/O on an open device handle, shared by the
// Falcon's FTDI transport and the wrist controller's transport.
//
// Two IN transfers are always queued, so data is taken off the bus as soon as
// the device releases it, and a write only submits a transfer: a haptic tick
// never waits on the bus. Incoming bytes collect in a fixed ring; nothing here
// allocates after construction.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "devices/transport/byte_stream.hpp"
#include "core/status.hpp"

struct libusb_context;
struct libusb_device_handle;
struct libusb_transfer;

namespace falconry::devices {

struct UsbBulkPipeOptions {
  unsigned char endpoint_in = 0x81;
  unsigned char endpoint_out = 0x02;
  int max_packet_bytes = 64;
  int status_bytes_per_packet = 0;  // FTDI chips start every IN packet with 2 modem-status bytes
};

class UsbBulkPipe {
 public:
  UsbBulkPipe(libusb_context* ctx, libusb_device_handle* handle, UsbBulkPipeOptions options);
  // Cancels what is queued and waits (at most a second) for the callbacks.
  ~UsbBulkPipe();
  UsbBulkPipe(const UsbBulkPipe&) = delete;
  UsbBulkPipe& operator=(const UsbBulkPipe&) = delete;

  // Queues the IN transfers. Call once, after the device is set up.
  Status start();

  IoResult write(std::span<const std::uint8_t> bytes);
  IoResult read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout);

  // Takes in what already completed, then drops everything buffered.
  void drop_buffered();
  void handle_events(std::chrono::microseconds timeout);

  bool gone() const { return gone_; }
  void mark_gone() { gone_ = true; }

 private:
  struct Transfer;
  static void on_in(libusb_transfer* transfer);
  static void on_out(libusb_transfer* transfer);
  bool any_in_flight() const;

  libusb_context* ctx_;
  libusb_device_handle* handle_;
  UsbBulkPipeOptions options_;
  std::vector<std::unique_ptr<Transfer>> in_;
  std::vector<std::unique_ptr<Transfer>> out_;
  bool gone_ = false;
  bool closing_ = false;
  int in_failures_in_row_ = 0;
  std::uint64_t out_failures_ = 0;
  std::uint64_t out_failures_reported_ = 0;

  static constexpr std::size_t kRingBytes = 1 << 14;
  std::array<std::uint8_t, kRingBytes> ring_{};
  std::size_t ring_head_ = 0;
  std::size_t ring_size_ = 0;
};

// "Permission denied ... install the udev rule" and friends, for libusb codes.
std::string usb_open_problem(int libusb_error, const char* device_name, const char* udev_advice);

}  // namespace falconry::devices
