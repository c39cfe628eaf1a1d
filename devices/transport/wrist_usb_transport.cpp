#include "devices/transport/wrist_usb_transport.hpp"
#include "core/text.hpp"

#include <libusb.h>

#include <cstdio>

namespace falconry::devices {

namespace {
constexpr const char* kWristUdevAdvice =
    "Permission denied: install Falconry's udev rule for the wrist controller and replug it: "
    "sudo cp assets/udev/99-falconry-wrist.rules /etc/udev/rules.d/ && sudo udevadm control --reload-rules && "
    "sudo udevadm trigger";
}  // namespace

std::unique_ptr<WristUsbTransport> WristUsbTransport::open(const std::string& serial, Status& status,
                                                           std::uint16_t vendor, std::uint16_t product) {
  libusb_context* ctx = nullptr;
  if (int rc = libusb_init(&ctx); rc != 0) {
    status = Status::error(std::string("cannot start libusb: ") + libusb_error_name(rc));
    return nullptr;
  }
  char id[16];
  std::snprintf(id, sizeof id, "%04x:%04x", vendor, product);
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  libusb_device_handle* handle = nullptr;
  std::string found_serial;
  std::string problem;
  for (ssize_t i = 0; i < n && !handle; ++i) {
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(list[i], &desc) != 0) continue;
    if (desc.idVendor != vendor || desc.idProduct != product) continue;
    libusb_device_handle* h = nullptr;
    if (int rc = libusb_open(list[i], &h); rc != 0) {
      problem = usb_open_problem(rc, "wrist controller", kWristUdevAdvice);
      continue;
    }
    unsigned char s[128] = {};
    if (desc.iSerialNumber) libusb_get_string_descriptor_ascii(h, desc.iSerialNumber, s, sizeof s);
    const std::string this_serial = reinterpret_cast<const char*>(s);
    if (!serial.empty() && this_serial != serial) {
      libusb_close(h);
      continue;
    }
    handle = h;
    found_serial = this_serial;
  }
  if (n >= 0) libusb_free_device_list(list, 1);
  if (!handle) {
    libusb_exit(ctx);
    status = Status::error(problem.empty() ? std::string("no wrist controller found (USB ") + id +
                                                 (serial.empty() ? "" : ", serial " + printable(serial)) +
                                                 "). Plug it in"
                                           : problem);
    return nullptr;
  }
  libusb_set_auto_detach_kernel_driver(handle, 1);
  if (int rc = libusb_claim_interface(handle, 0); rc != 0) {
    libusb_close(handle);
    libusb_exit(ctx);
    status = Status::error("cannot claim the wrist controller's interface: " +
                           usb_open_problem(rc, "wrist controller", kWristUdevAdvice));
    return nullptr;
  }
  std::unique_ptr<WristUsbTransport> t(new WristUsbTransport(ctx, handle, found_serial));
  UsbBulkPipeOptions o;
  o.endpoint_in = 0x81;
  o.endpoint_out = 0x01;
  t->pipe_ = std::make_unique<UsbBulkPipe>(ctx, handle, o);
  status = t->pipe_->start();
  if (!status) return nullptr;
  return t;
}

WristUsbTransport::WristUsbTransport(libusb_context* ctx, libusb_device_handle* handle, std::string serial)
    : ctx_(ctx), handle_(handle), serial_(std::move(serial)) {
  if (serial_.empty()) serial_ = "(no serial)";
}

WristUsbTransport::~WristUsbTransport() {
  pipe_.reset();
  libusb_release_interface(handle_, 0);
  libusb_close(handle_);
  libusb_exit(ctx_);
}

}  // namespace falconry::devices
