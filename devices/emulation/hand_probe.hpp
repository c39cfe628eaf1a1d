// What an emulated operator's hand does to the device, as sensors in its grip
// would read it: for the record, and for the checks of what a person would
// feel. Read on the haptic thread, where the emulators run the hands.
#pragma once

#include <array>
#include <vector>

#include "core/eigen_types.hpp"
#include "devices/composite/dual_falcon.hpp"
#include "devices/emulation/operator_hand.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "devices/haptic_device.hpp"

namespace falconry::devices {

struct HandReading {
  Vec3 force_N = Vec3::Zero();          // on the tool, device frame
  Vec3 torque_Nm = Vec3::Zero();        // about the tool point, device frame
  Vec3 joint_torque_Nm = Vec3::Zero();  // on the wrist's joints 4-6 (seed 001's sensor); zero without a wrist
};

class HandProbe {
 public:
  virtual ~HandProbe() = default;
  virtual HandReading reading(const DeviceSample& sample) const = 0;
};

// The hands of an emulated device: a spring-damper on each Falcon's grip,
// and on the wrist's joints when there is a wrist.
class EmulatedHands final : public HandProbe {
 public:
  // one Falcon (or the wrist's Falcon): one grip; the stylus: two grips and its geometry
  EmulatedHands(std::vector<const ScriptedHand*> grips, const DualFalconGeometry* stylus = nullptr,
                const WristHand* wrist = nullptr)
      : grips_(std::move(grips)), stylus_(stylus), wrist_(wrist) {}
  HandReading reading(const DeviceSample& sample) const override;

 private:
  std::vector<const ScriptedHand*> grips_;
  const DualFalconGeometry* stylus_;
  const WristHand* wrist_;
};

}  // namespace falconry::devices
