#include "devices/transport/usb_bulk_pipe.hpp"

#include <libusb.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace falconry::devices {

namespace {
constexpr int kInTransferBytes = 256;  // four 64-byte packets
constexpr int kOutTransferBytes = 512;
constexpr int kInFlightIn = 2;
constexpr int kOutPool = 16;
constexpr unsigned kOutTimeoutMs = 1000;
// a run of failed IN transfers (stall, babble, timeouts) means the device is not usable
constexpr int kMaxFailedInRow = 10;
}  // namespace

struct UsbBulkPipe::Transfer {
  UsbBulkPipe* owner = nullptr;
  libusb_transfer* usb = nullptr;
  std::vector<unsigned char> buffer;
  bool in_flight = false;

  ~Transfer() {
    if (usb) libusb_free_transfer(usb);
  }
};

std::string usb_open_problem(int rc, const char* device_name, const char* udev_advice) {
  switch (rc) {
    case LIBUSB_ERROR_ACCESS: return udev_advice;
    case LIBUSB_ERROR_BUSY:
      return std::string("the ") + device_name +
             " is in use by another program (or a kernel driver); close it and try again";
    case LIBUSB_ERROR_NO_DEVICE: return std::string("the ") + device_name + " was unplugged while it was being opened";
    default: return std::string("USB error: ") + libusb_error_name(rc);
  }
}

UsbBulkPipe::UsbBulkPipe(libusb_context* ctx, libusb_device_handle* handle, UsbBulkPipeOptions options)
    : ctx_(ctx), handle_(handle), options_(options) {}

bool UsbBulkPipe::any_in_flight() const {
  return std::any_of(in_.begin(), in_.end(), [](auto& t) { return t->in_flight; }) ||
         std::any_of(out_.begin(), out_.end(), [](auto& t) { return t->in_flight; });
}

UsbBulkPipe::~UsbBulkPipe() {
  // stop resubmitting, cancel each queued transfer once, and let its callback
  // run before anything is freed; only a callback clears in_flight
  closing_ = true;
  for (auto* pool : {&in_, &out_}) {
    for (auto& t : *pool) {
      if (t->in_flight && libusb_cancel_transfer(t->usb) == LIBUSB_ERROR_NO_DEVICE) gone_ = true;
    }
  }
  for (int i = 0; i < 100 && any_in_flight(); ++i) handle_events(std::chrono::milliseconds(10));
  if (any_in_flight()) {
    // libusb still owns them: leaking is safe, freeing is not
    for (auto* pool : {&in_, &out_}) {
      for (auto& t : *pool) {
        if (t->in_flight) (void)t.release();
      }
    }
  }
}

Status UsbBulkPipe::start() {
  for (int i = 0; i < kInFlightIn + kOutPool; ++i) {
    auto t = std::make_unique<Transfer>();
    t->owner = this;
    t->usb = libusb_alloc_transfer(0);
    if (!t->usb) return Status::error("cannot allocate USB transfers");
    const bool in = i < kInFlightIn;
    t->buffer.resize(in ? kInTransferBytes : kOutTransferBytes);
    (in ? in_ : out_).push_back(std::move(t));
  }
  for (auto& t : in_) {
    libusb_fill_bulk_transfer(t->usb, handle_, options_.endpoint_in, t->buffer.data(), kInTransferBytes, on_in,
                              t.get(), 0);
    if (int rc = libusb_submit_transfer(t->usb); rc != 0) {
      return Status::error(std::string("cannot start reading from the device: ") + libusb_error_name(rc));
    }
    t->in_flight = true;
  }
  return Status::ok();
}

void UsbBulkPipe::on_in(libusb_transfer* transfer) {
  auto* t = static_cast<Transfer*>(transfer->user_data);
  UsbBulkPipe& self = *t->owner;
  t->in_flight = false;
  if (transfer->status == LIBUSB_TRANSFER_NO_DEVICE) {
    self.gone_ = true;
    return;
  }
  if (transfer->status == LIBUSB_TRANSFER_CANCELLED || self.closing_) return;
  if (transfer->status != LIBUSB_TRANSFER_COMPLETED && ++self.in_failures_in_row_ >= kMaxFailedInRow) {
    self.gone_ = true;
    return;
  }
  if (transfer->status == LIBUSB_TRANSFER_COMPLETED) {
    self.in_failures_in_row_ = 0;
    // strip the status bytes at the start of every max-size packet
    const int packet = self.options_.max_packet_bytes;
    for (int start = 0; start < transfer->actual_length; start += packet) {
      const int end = std::min(start + packet, transfer->actual_length);
      for (int i = start + self.options_.status_bytes_per_packet; i < end; ++i) {
        if (self.ring_size_ == kRingBytes) break;  // overflow: drop, the parser resynchronises
        self.ring_[(self.ring_head_ + self.ring_size_) % kRingBytes] = transfer->buffer[i];
        ++self.ring_size_;
      }
    }
  }
  if (libusb_submit_transfer(transfer) == 0) {
    t->in_flight = true;
  } else {
    self.gone_ = true;
  }
}

void UsbBulkPipe::on_out(libusb_transfer* transfer) {
  auto* t = static_cast<Transfer*>(transfer->user_data);
  t->in_flight = false;
  if (transfer->status == LIBUSB_TRANSFER_NO_DEVICE) {
    t->owner->gone_ = true;
  } else if (transfer->status != LIBUSB_TRANSFER_COMPLETED && transfer->status != LIBUSB_TRANSFER_CANCELLED) {
    ++t->owner->out_failures_;  // reported by the next write()
  }
}

void UsbBulkPipe::handle_events(std::chrono::microseconds timeout) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1'000'000);
  tv.tv_usec = static_cast<suseconds_t>(timeout.count() % 1'000'000);
  libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
}

void UsbBulkPipe::drop_buffered() {
  handle_events(std::chrono::microseconds(0));
  ring_size_ = 0;
}

IoResult UsbBulkPipe::write(std::span<const std::uint8_t> bytes) {
  IoStatus status = IoStatus::ok;
  if (out_failures_ != out_failures_reported_) {
    // an earlier write failed on the bus after it was queued: say so once
    out_failures_reported_ = out_failures_;
    status = IoStatus::error;
  }
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    if (gone_) return {IoStatus::disconnected, sent};
    auto free_slot = std::find_if(out_.begin(), out_.end(), [](auto& t) { return !t->in_flight; });
    if (free_slot == out_.end()) {
      // every OUT transfer is still queued: let some complete, briefly
      handle_events(std::chrono::microseconds(200));
      free_slot = std::find_if(out_.begin(), out_.end(), [](auto& t) { return !t->in_flight; });
      if (free_slot == out_.end()) return {IoStatus::error, sent};
    }
    Transfer& t = **free_slot;
    const std::size_t n = std::min(bytes.size() - sent, t.buffer.size());
    std::memcpy(t.buffer.data(), bytes.data() + sent, n);
    libusb_fill_bulk_transfer(t.usb, handle_, options_.endpoint_out, t.buffer.data(), static_cast<int>(n), on_out,
                              &t, kOutTimeoutMs);
    const int rc = libusb_submit_transfer(t.usb);
    if (rc == LIBUSB_ERROR_NO_DEVICE) {
      gone_ = true;
      return {IoStatus::disconnected, sent};
    }
    if (rc != 0) return {IoStatus::error, sent};
    t.in_flight = true;
    sent += n;
  }
  return {status, sent};
}

IoResult UsbBulkPipe::read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) {
  handle_events(std::chrono::microseconds(0));
  if (ring_size_ == 0 && timeout.count() > 0) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (ring_size_ == 0 && !gone_) {
      const auto left =
          std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      handle_events(left);
    }
  }
  const std::size_t n = std::min(buffer.size(), ring_size_);
  for (std::size_t i = 0; i < n; ++i) buffer[i] = ring_[(ring_head_ + i) % kRingBytes];
  ring_head_ = (ring_head_ + n) % kRingBytes;
  ring_size_ -= n;
  if (n == 0 && gone_) return {IoStatus::disconnected, 0};
  return {IoStatus::ok, n};
}

}  // namespace falconry::devices
