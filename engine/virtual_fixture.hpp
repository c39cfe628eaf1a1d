// Virtual fixtures: forces the device renders whatever the scene asks, to keep
// the hand within what the mechanism can do. The runtime adds them to the
// task's wrench before the force guard, so they are limited and ramped in
// like any other force.
#pragma once

#include "core/eigen_types.hpp"
#include "devices/composite/dual_falcon.hpp"
#include "devices/haptic_device.hpp"

namespace falconry::engine {

class VirtualFixture {
 public:
  virtual ~VirtualFixture() = default;
  // the fixture's wrench at the tool point, device frame (zero where it does not act)
  virtual Wrench wrench(const devices::DeviceSample& sample) const = 0;
};

// Seed 000 section 4: a sphere around each Falcon's workspace that pushes the
// grip back before the mechanism reaches the limits where its joints stick.
struct SphericalConstraint {
  Vec3 centre_m = Vec3(-0.210, 0.0, 0.0);  // from the workspace centre, device frame (paper: 210 mm along -X)
  double radius_m = 0.223;                 // paper
  double stiffness_N_m = 1000.0;           // paper

  // zero inside; outside, a spring along the normal toward the centre
  Vec3 force_N(const Vec3& position_m) const;
};

// The constraint on each Falcon of the 5-DOF stylus, as the wrench its two
// grip forces make at the handle.
class StylusSphericalConstraint final : public VirtualFixture {
 public:
  StylusSphericalConstraint(const devices::DualFalconGeometry& geometry, const SphericalConstraint& constraint)
      : geometry_(geometry), constraint_(constraint) {}
  Wrench wrench(const devices::DeviceSample& sample) const override;
  const SphericalConstraint& constraint() const { return constraint_; }

 private:
  devices::DualFalconGeometry geometry_;
  SphericalConstraint constraint_;
};

}  // namespace falconry::engine
