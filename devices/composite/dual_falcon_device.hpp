// The 5-DOF stylus of seed 000 as a HapticDevice: two Falcons, the stylus
// mapping between them (composite_mapping.hpp).
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "devices/composite/composite_mapping.hpp"
#include "devices/composite/dual_falcon.hpp"
#include "devices/falcon/falcon_device.hpp"

namespace falconry::devices {

// The 5-DOF stylus of seed 000. `per_falcon_force` (e.g. the spherical
// constraint) is added to each Falcon's share before saturation.
class DualFalconDevice final : public HapticDevice {
 public:
  using PerFalconForce = std::function<Vec3(const Vec3& falcon_position_m)>;
  DualFalconDevice(std::array<FalconDriver*, 2> drivers, const DualFalconGeometry& geometry,
                   std::vector<std::uint8_t> firmware, PerFalconForce per_falcon_force = {});
  std::string name() const override { return "dual-Falcon stylus (5-DOF)"; }
  int degrees_of_freedom() const override { return 5; }
  Status start(Clock& clock) override;
  void stop() override;
  void read(Nanos now) override;
  void write(const Vec3& force_N, const Vec3& torque_Nm) override;
  const DeviceSample& sample() const override { return sample_; }
  const DeviceOutput& output() const override { return output_; }
  bool connected() const override;
  const StylusPose& pose() const { return mapping_.pose(); }
  const StylusWrench& wrench() const { return mapping_.wrench(); }

 private:
  std::array<FalconDriver*, 2> drivers_;
  DualFalconGeometry geometry_;
  DualFalconMapping mapping_;
  std::vector<std::uint8_t> firmware_;
  PerFalconForce per_falcon_force_;
  DeviceSample sample_;
  DeviceOutput output_;
};

}  // namespace falconry::devices
