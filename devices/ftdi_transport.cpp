#include "devices/ftdi_transport.hpp"

#include <libusb.h>
#include <ftdi.h>

#include <algorithm>
#include <cstring>

namespace falconry::devices {

const char* const kUdevAdvice =
    "Permission denied: install Falconry's udev rule and replug the Falcon: "
    "sudo cp assets/udev/99-novint-falcon.rules /etc/udev/rules.d/ && "
    "sudo udevadm control --reload-rules && sudo udevadm trigger (see docs/hardware.md)";

namespace {

constexpr unsigned char kEndpointIn = 0x81;
constexpr unsigned char kEndpointOut = 0x02;
constexpr int kFtdiStatusBytes = 2;     // every IN packet starts with two modem-status bytes
constexpr int kInTransferBytes = 256;   // four 64-byte packets
constexpr int kOutTransferBytes = 512;
constexpr int kInFlightIn = 2;
constexpr int kOutPool = 16;

std::string usb_problem(int rc) {
  switch (rc) {
    case LIBUSB_ERROR_ACCESS: return kUdevAdvice;
    case LIBUSB_ERROR_BUSY:
      return "the Falcon is in use by another program (or a kernel driver); close it and try again";
    case LIBUSB_ERROR_NO_DEVICE: return "the Falcon was unplugged while it was being opened";
    default: return std::string("USB error: ") + libusb_error_name(rc);
  }
}

}  // namespace

struct FtdiTransport::Transfer {
  FtdiTransport* owner = nullptr;
  libusb_transfer* usb = nullptr;
  std::vector<unsigned char> buffer;
  bool in_flight = false;

  ~Transfer() {
    if (usb) libusb_free_transfer(usb);
  }
};

std::vector<FalconUsbDevice> list_falcons(std::string& error) {
  std::vector<FalconUsbDevice> found;
  libusb_context* ctx = nullptr;
  if (int rc = libusb_init(&ctx); rc != 0) {
    error = std::string("cannot start libusb: ") + libusb_error_name(rc);
    return found;
  }
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  if (n < 0) {
    error = std::string("cannot list USB devices: ") + libusb_error_name(static_cast<int>(n));
    libusb_exit(ctx);
    return found;
  }
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(list[i], &desc) != 0) continue;
    if (desc.idVendor != kFalconVendorId || desc.idProduct != kFalconProductId) continue;
    FalconUsbDevice dev;
    dev.bus = libusb_get_bus_number(list[i]);
    dev.address = libusb_get_device_address(list[i]);
    libusb_device_handle* handle = nullptr;
    if (int rc = libusb_open(list[i], &handle); rc != 0) {
      dev.problem = usb_problem(rc);
    } else {
      unsigned char serial[128] = {};
      if (desc.iSerialNumber != 0 &&
          libusb_get_string_descriptor_ascii(handle, desc.iSerialNumber, serial, sizeof serial) > 0) {
        dev.serial = reinterpret_cast<const char*>(serial);
      }
      dev.accessible = true;
      libusb_close(handle);
    }
    found.push_back(dev);
  }
  libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return found;
}

std::unique_ptr<FtdiTransport> FtdiTransport::open(const std::string& serial, Status& status) {
  ftdi_context* ftdi = ftdi_new();
  if (!ftdi) {
    status = Status::error("cannot start libftdi (out of memory)");
    return nullptr;
  }
  ftdi_set_interface(ftdi, INTERFACE_A);
  const int rc = ftdi_usb_open_desc(ftdi, kFalconVendorId, kFalconProductId, nullptr,
                                    serial.empty() ? nullptr : serial.c_str());
  if (rc < 0) {
    std::string what = ftdi_get_error_string(ftdi);
    ftdi_free(ftdi);
    std::string who = serial.empty() ? "a Falcon" : "the Falcon with serial " + serial;
    if (rc == -3) {
      status = Status::error("no Falcon found (USB 0403:cb48" + (serial.empty() ? "" : ", serial " + serial) +
                             "). Plug it in and switch its power on, or run with --device emulated; "
                             "'falconry devices' lists what is connected");
    } else if (rc == -4 || rc == -5 || what.find("ermission") != std::string::npos ||
               what.find("access") != std::string::npos) {
      status = Status::error("cannot open " + who + " (" + what + "). " + kUdevAdvice);
    } else {
      status = Status::error("cannot open " + who + ": " + what);
    }
    return nullptr;
  }
  std::unique_ptr<FtdiTransport> t(new FtdiTransport(ftdi, serial));
  status = t->start_streaming();
  if (!status) return nullptr;
  return t;
}

FtdiTransport::FtdiTransport(ftdi_context* ftdi, std::string serial) : ftdi_(ftdi), serial_(std::move(serial)) {
  if (serial_.empty()) serial_ = "(first found)";
}

FtdiTransport::~FtdiTransport() {
  // stop resubmitting, cancel each queued transfer once, and let its callback
  // run before anything is freed; only a callback clears in_flight
  closing_ = true;
  for (auto* pool : {&in_, &out_}) {
    for (auto& t : *pool) {
      if (t->in_flight && libusb_cancel_transfer(t->usb) == LIBUSB_ERROR_NO_DEVICE) gone_ = true;
    }
  }
  auto any_in_flight = [this] {
    return std::any_of(in_.begin(), in_.end(), [](auto& t) { return t->in_flight; }) ||
           std::any_of(out_.begin(), out_.end(), [](auto& t) { return t->in_flight; });
  };
  for (int i = 0; i < 100 && any_in_flight(); ++i) handle_events(std::chrono::milliseconds(10));
  if (any_in_flight()) {
    // libusb still owns them: leaking is safe, freeing is not
    for (auto* pool : {&in_, &out_}) {
      for (auto& t : *pool) {
        if (t->in_flight) t.release();
      }
    }
  }
  in_.clear();
  out_.clear();
  ftdi_usb_close(ftdi_);
  ftdi_free(ftdi_);
}

Status FtdiTransport::check(int rc, const char* what) {
  if (rc >= 0) return Status::ok();
  // libftdi's own codes do not say whether the device is gone: ask libusb
  int config = 0;
  if (rc == -666 || libusb_get_configuration(ftdi_->usb_dev, &config) == LIBUSB_ERROR_NO_DEVICE) {
    gone_ = true;
    return Status::error(std::string(what) + " failed: the Falcon was unplugged");
  }
  return Status::error(std::string(what) + " failed: " + ftdi_get_error_string(ftdi_));
}

Status FtdiTransport::start_streaming() {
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
    libusb_fill_bulk_transfer(t->usb, ftdi_->usb_dev, kEndpointIn, t->buffer.data(), kInTransferBytes, on_in,
                              t.get(), 0);
    if (int rc = libusb_submit_transfer(t->usb); rc != 0) {
      return Status::error(std::string("cannot start reading from the Falcon: ") + usb_problem(rc));
    }
    t->in_flight = true;
  }
  return Status::ok();
}

void FtdiTransport::on_in(libusb_transfer* transfer) {
  auto* t = static_cast<Transfer*>(transfer->user_data);
  FtdiTransport& self = *t->owner;
  t->in_flight = false;
  if (transfer->status == LIBUSB_TRANSFER_NO_DEVICE) {
    self.gone_ = true;
    return;
  }
  if (transfer->status == LIBUSB_TRANSFER_CANCELLED || self.closing_) return;
  // a run of failed transfers (stall, babble, timeouts) means the device is not usable
  constexpr int kMaxFailedInRow = 10;
  if (transfer->status != LIBUSB_TRANSFER_COMPLETED && ++self.in_failures_in_row_ >= kMaxFailedInRow) {
    self.gone_ = true;
    return;
  }
  if (transfer->status == LIBUSB_TRANSFER_COMPLETED) {
    self.in_failures_in_row_ = 0;
    // strip the two status bytes at the start of every max-size packet
    const int packet = static_cast<int>(self.ftdi_->max_packet_size ? self.ftdi_->max_packet_size : 64);
    for (int start = 0; start < transfer->actual_length; start += packet) {
      const int end = std::min(start + packet, transfer->actual_length);
      for (int i = start + kFtdiStatusBytes; i < end; ++i) {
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

void FtdiTransport::on_out(libusb_transfer* transfer) {
  auto* t = static_cast<Transfer*>(transfer->user_data);
  t->in_flight = false;
  if (transfer->status == LIBUSB_TRANSFER_NO_DEVICE) t->owner->gone_ = true;
  else if (transfer->status != LIBUSB_TRANSFER_COMPLETED && transfer->status != LIBUSB_TRANSFER_CANCELLED) {
    ++t->owner->out_failures_;  // reported by the next write()
  }
}

void FtdiTransport::handle_events(std::chrono::microseconds timeout) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1'000'000);
  tv.tv_usec = static_cast<suseconds_t>(timeout.count() % 1'000'000);
  libusb_handle_events_timeout_completed(ftdi_->usb_ctx, &tv, nullptr);
}

std::size_t FtdiTransport::take(std::span<std::uint8_t> buffer) {
  const std::size_t n = std::min(buffer.size(), ring_size_);
  for (std::size_t i = 0; i < n; ++i) buffer[i] = ring_[(ring_head_ + i) % kRingBytes];
  ring_head_ = (ring_head_ + n) % kRingBytes;
  ring_size_ -= n;
  return n;
}

Status FtdiTransport::purge() {
  if (gone_) return Status::error("purge: the Falcon is unplugged");
  // take in what already reached the host, flush the chip, then drop it all:
  // bytes that complete after the flush were sent after it
  handle_events(std::chrono::microseconds(0));
  Status s = check(ftdi_tcioflush(ftdi_), "purge");
  handle_events(std::chrono::microseconds(0));
  ring_size_ = 0;
  return s;
}

Status FtdiTransport::set_latency_timer_ms(int ms) {
  return check(ftdi_set_latency_timer(ftdi_, static_cast<unsigned char>(ms)), "set latency timer");
}

Status FtdiTransport::set_baud_rate(int baud) { return check(ftdi_set_baudrate(ftdi_, baud), "set baud rate"); }

Status FtdiTransport::set_line_8n1_no_flow_control() {
  if (Status s = check(ftdi_set_line_property(ftdi_, BITS_8, STOP_BIT_1, NONE), "set 8N1"); !s) return s;
  return check(ftdi_setflowctrl(ftdi_, SIO_DISABLE_FLOW_CTRL), "disable flow control");
}

Status FtdiTransport::set_dtr(bool high) { return check(ftdi_setdtr(ftdi_, high ? 1 : 0), "set DTR"); }

Status FtdiTransport::set_rts(bool high) { return check(ftdi_setrts(ftdi_, high ? 1 : 0), "set RTS"); }

IoResult FtdiTransport::write(std::span<const std::uint8_t> bytes) {
  if (out_failures_ != out_failures_reported_) {
    // an earlier write failed on the bus after it was queued: say so once
    out_failures_reported_ = out_failures_;
    if (!gone_) {
      const IoResult queued = write(bytes);
      return {queued.status == IoStatus::ok ? IoStatus::error : queued.status, queued.bytes};
    }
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
    libusb_fill_bulk_transfer(t.usb, ftdi_->usb_dev, kEndpointOut, t.buffer.data(), static_cast<int>(n), on_out,
                              &t, 1000);
    const int rc = libusb_submit_transfer(t.usb);
    if (rc == LIBUSB_ERROR_NO_DEVICE) {
      gone_ = true;
      return {IoStatus::disconnected, sent};
    }
    if (rc != 0) return {IoStatus::error, sent};
    t.in_flight = true;
    sent += n;
  }
  return {IoStatus::ok, sent};
}

IoResult FtdiTransport::read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) {
  handle_events(std::chrono::microseconds(0));
  if (ring_size_ == 0 && timeout.count() > 0) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (ring_size_ == 0 && !gone_) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      handle_events(left);
    }
  }
  const std::size_t n = take(buffer);
  if (n == 0 && gone_) return {IoStatus::disconnected, 0};
  return {IoStatus::ok, n};
}

}  // namespace falconry::devices
