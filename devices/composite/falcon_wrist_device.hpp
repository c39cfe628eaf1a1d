// The 6-DOF Falcon with the spherical wrist of seed 001 as a HapticDevice.
#pragma once

#include <vector>

#include "devices/composite/composite_mapping.hpp"
#include "devices/falcon/falcon_device.hpp"
#include "devices/wrist/wrist_driver.hpp"

namespace falconry::devices {

// The 6-DOF Falcon with the spherical wrist of seed 001.
class FalconWristDevice final : public SampledDevice {
 public:
  FalconWristDevice(FalconDriver& falcon, WristDriver& wrist, const WristParams& params,
                    std::vector<std::uint8_t> firmware);
  std::string name() const override { return "Falcon + wrist (6-DOF)"; }
  int degrees_of_freedom() const override { return 6; }
  using HapticDevice::start;
  Status start(Clock& clock, const StartProgress& progress) override;
  void stop() override;
  DeviceStatus read(Nanos now) override;
  DeviceStatus write(const Vec3& force_N, const Vec3& torque_Nm) override;
  void clear_faults() override {
    falcon_.clear_faults();
    wrist_.clear_faults();
  }
  void cancel_start() override { falcon_.cancel_start(); }

 private:
  FalconDriver& falcon_;
  WristDriver& wrist_;
  FalconWristMapping mapping_;
  Vec3 tool_home_m_;  // the tool's home (tool_home_device_m): the sample measures from it
  std::vector<std::uint8_t> firmware_;
  bool parts_ok_ = true;  // every part read well this tick
};

}  // namespace falconry::devices
