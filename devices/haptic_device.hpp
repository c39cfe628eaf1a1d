// Any haptic device as the engine sees it: a lifecycle (start: firmware,
// homing, activation of every part; stop: zero output, deactivate) and a
// real-time read()/write() of a pose and a wrench in the device frame.
// The single Falcon, the 5-DOF stylus and the 6-DOF wrist all implement it,
// on real drivers or on drivers over emulators alike.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "core/clock.hpp"
#include "core/eigen_types.hpp"
#include "core/status.hpp"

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

}  // namespace falconry::devices
