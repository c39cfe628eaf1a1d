#include "devices/transport/ftdi_transport.hpp"

#include "core/text.hpp"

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

constexpr int kFtdiStatusBytes = 2;  // every IN packet starts with two modem-status bytes

std::string usb_problem(int rc) { return usb_open_problem(rc, "Falcon", kUdevAdvice); }

}  // namespace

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
    std::string who = serial.empty() ? "a Falcon" : "the Falcon with serial " + printable(serial);
    if (rc == -3) {
      status = Status::error("no Falcon found (USB 0403:cb48" + (serial.empty() ? "" : ", serial " + printable(serial)) +
                             "). Plug it in and switch its power on; 'falconry devices' lists what is connected");
    } else if (rc == -4 || rc == -5 || what.find("ermission") != std::string::npos ||
               what.find("access") != std::string::npos) {
      status = Status::error("cannot open " + who + " (" + what + "). " + kUdevAdvice);
    } else {
      status = Status::error("cannot open " + who + ": " + what);
    }
    return nullptr;
  }
  std::unique_ptr<FtdiTransport> t(new FtdiTransport(ftdi, serial));
  UsbBulkPipeOptions o;
  o.endpoint_in = 0x81;
  o.endpoint_out = 0x02;
  o.max_packet_bytes = static_cast<int>(ftdi->max_packet_size ? ftdi->max_packet_size : 64);
  o.status_bytes_per_packet = kFtdiStatusBytes;
  t->pipe_ = std::make_unique<UsbBulkPipe>(ftdi->usb_ctx, ftdi->usb_dev, o);
  status = t->pipe_->start();
  if (!status) {
    status = Status::error("cannot start reading from the Falcon: " + status.message());
    return nullptr;
  }
  return t;
}

FtdiTransport::FtdiTransport(ftdi_context* ftdi, std::string serial) : ftdi_(ftdi), serial_(std::move(serial)) {
  if (serial_.empty()) serial_ = "(first found)";
}

FtdiTransport::~FtdiTransport() {
  pipe_.reset();  // its transfers go before the handle they use
  ftdi_usb_close(ftdi_);
  ftdi_free(ftdi_);
}

Status FtdiTransport::check(int rc, const char* what) {
  if (rc >= 0) return Status::ok();
  // libftdi's own codes do not say whether the device is gone: ask libusb
  int config = 0;
  if (rc == -666 || libusb_get_configuration(ftdi_->usb_dev, &config) == LIBUSB_ERROR_NO_DEVICE) {
    if (pipe_) pipe_->mark_gone();
    return Status::error(std::string(what) + " failed: the Falcon was unplugged");
  }
  return Status::error(std::string(what) + " failed: " + ftdi_get_error_string(ftdi_));
}

Status FtdiTransport::purge() {
  if (pipe_->gone()) return Status::error("purge: the Falcon is unplugged");
  // take in what already reached the host, flush the chip, then drop it all:
  // bytes that complete after the flush were sent after it
  pipe_->drop_buffered();
  Status s = check(ftdi_tcioflush(ftdi_), "purge");
  pipe_->drop_buffered();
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

}  // namespace falconry::devices
