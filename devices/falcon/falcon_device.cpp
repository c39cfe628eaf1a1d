#include "devices/falcon/falcon_device.hpp"

namespace falconry::devices {

Status start_falcon(FalconDriver& d, std::span<const std::uint8_t> firmware, Clock& clock, const char* which) {
  Status s = d.load_firmware(firmware);
  if (s) s = d.home(clock);
  if (s) s = d.activate();
  if (!s) return Status::error(std::string(which) + ": " + s.message());
  return s;
}

void copy_falcon_output(const FalconState& st, DeviceOutput& out, int slot) {
  for (int i = 0; i < 3; ++i) {
    out.joint_torque_Nm[static_cast<std::size_t>(3 * slot + i)] = st.torque_Nm[i];
    out.motor_commands[static_cast<std::size_t>(3 * slot + i)] = st.commands.counts[i];
  }
}

FalconDevice::FalconDevice(FalconDriver& driver, std::vector<std::uint8_t> firmware)
    : driver_(driver), firmware_(std::move(firmware)) {}

Status FalconDevice::start(Clock& clock) { return start_falcon(driver_, firmware_, clock, "Falcon"); }

void FalconDevice::read(Nanos now) {
  driver_.read(now);
  const FalconState& st = driver_.state();
  sample_.valid = st.position_valid;
  sample_.position_m = st.position_m;
  sample_.velocity_m_s = st.velocity_m_s;
  sample_.buttons = st.buttons;
  sample_.falcon_position_m[0] = st.position_m;
}

void FalconDevice::write(const Vec3& force_N, const Vec3&) {
  driver_.write(force_N);
  const FalconState& st = driver_.state();
  output_.force_N = st.force_N;
  output_.torque_Nm.setZero();
  output_.saturated = st.commands.saturated;
  copy_falcon_output(st, output_, 0);
}

}  // namespace falconry::devices
