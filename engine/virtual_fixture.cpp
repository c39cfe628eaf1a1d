#include "engine/virtual_fixture.hpp"

namespace falconry::engine {

Vec3 SphericalConstraint::force_N(const Vec3& position_m) const {
  const Vec3 d = position_m - centre_m;
  const double r = d.norm();
  if (r <= radius_m || r == 0.0) return Vec3::Zero();
  return -stiffness_N_m * (r - radius_m) * (d / r);
}

Wrench StylusSphericalConstraint::wrench(const devices::DeviceSample& s) const {
  const std::array<Vec3, 2>& p = s.falcon_position_m;
  const std::array<Vec3, 2> forces{constraint_.force_N(p[0]), constraint_.force_N(p[1])};
  if (forces[0].isZero() && forces[1].isZero()) return Wrench{};
  return devices::grip_forces_at_handle(geometry_, devices::stylus_pose(geometry_, p[0], p[1]), forces);
}

}  // namespace falconry::engine
