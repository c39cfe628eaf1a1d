// Any haptic device as the engine sees it: a lifecycle (start: firmware,
// homing, activation of every part; stop: zero output, deactivate) and a
// real-time read()/write() of a pose and a wrench in the device frame.
// The single Falcon, the 5-DOF stylus and the 6-DOF wrist all implement it,
// on real drivers or on drivers over emulators alike.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/clock.hpp"
#include "devices/composite_mapping.hpp"
#include "devices/dual_falcon.hpp"
#include "core/eigen_types.hpp"
#include "devices/falcon_driver.hpp"
#include "devices/falcon_wrist.hpp"
#include "core/status.hpp"
#include "devices/wrist_driver.hpp"

namespace falconry::devices {

struct DeviceSample {
  bool valid = false;
  Vec3 position_m = Vec3::Zero();  // the tool point, device frame
  Vec3 velocity_m_s = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // identity on a 3-DOF device
  std::uint8_t buttons = 0;
  std::array<Vec3, 2> falcon_position_m{Vec3::Zero(), Vec3::Zero()};  // each Falcon, its own device frame
};

struct DeviceOutput {
  Vec3 force_N = Vec3::Zero();  // as rendered, after the device's own saturation
  Vec3 torque_Nm = Vec3::Zero();
  std::array<double, 9> joint_torque_Nm{};
  std::array<std::int16_t, 6> motor_commands{};
  bool saturated = false;
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  virtual std::string name() const = 0;
  virtual int degrees_of_freedom() const = 0;
  virtual Status start(Clock& clock) = 0;
  virtual void stop() = 0;
  // --- real-time ---
  virtual void read(Nanos now) = 0;
  // a wrench at the tool point, device frame; what cannot be rendered is dropped
  virtual void write(const Vec3& force_N, const Vec3& torque_Nm) = 0;
  virtual const DeviceSample& sample() const = 0;
  virtual const DeviceOutput& output() const = 0;
  virtual bool connected() const = 0;
};

// One Falcon: force only.
class FalconDevice final : public HapticDevice {
 public:
  FalconDevice(FalconDriver& driver, std::vector<std::uint8_t> firmware);
  std::string name() const override { return "Falcon"; }
  int degrees_of_freedom() const override { return 3; }
  Status start(Clock& clock) override;
  void stop() override { driver_.deactivate(); }
  void read(Nanos now) override;
  void write(const Vec3& force_N, const Vec3& torque_Nm) override;
  const DeviceSample& sample() const override { return sample_; }
  const DeviceOutput& output() const override { return output_; }
  bool connected() const override { return driver_.state().connected(); }

 private:
  FalconDriver& driver_;
  std::vector<std::uint8_t> firmware_;
  DeviceSample sample_;
  DeviceOutput output_;
};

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

// The 6-DOF Falcon with the spherical wrist of seed 001.
class FalconWristDevice final : public HapticDevice {
 public:
  FalconWristDevice(FalconDriver& falcon, WristDriver& wrist, const WristParams& params,
                    std::vector<std::uint8_t> firmware);
  std::string name() const override { return "Falcon + wrist (6-DOF)"; }
  int degrees_of_freedom() const override { return 6; }
  Status start(Clock& clock) override;
  void stop() override;
  void read(Nanos now) override;
  void write(const Vec3& force_N, const Vec3& torque_Nm) override;
  const DeviceSample& sample() const override { return sample_; }
  const DeviceOutput& output() const override { return output_; }
  bool connected() const override { return falcon_.state().connected() && wrist_.state().connected(); }

 private:
  FalconDriver& falcon_;
  WristDriver& wrist_;
  WristParams params_;
  std::vector<std::uint8_t> firmware_;
  Mat3 jacobian_w_ = Mat3::Zero();
  DeviceSample sample_;
  DeviceOutput output_;
};

}  // namespace falconry::devices
