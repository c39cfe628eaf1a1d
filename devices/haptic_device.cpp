#include "devices/haptic_device.hpp"

namespace falconry::devices {

const char* to_string(DeviceStatus status) {
  switch (status) {
    case DeviceStatus::ok: return "ok";
    case DeviceStatus::error: return "error";
    case DeviceStatus::disconnected: return "disconnected";
  }
  return "unknown";
}

}  // namespace falconry::devices
