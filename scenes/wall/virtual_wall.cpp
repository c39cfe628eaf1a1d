#include "scenes/wall/virtual_wall.hpp"

namespace falconry::scenes {

WallContact wall_force(const VirtualWallParams& wall, const Vec3& position_m, const Vec3& velocity_m_s) {
  WallContact c;
  const Vec3 n = wall.normal.normalized();
  c.penetration_m = wall.offset_m - n.dot(position_m);
  if (c.penetration_m <= 0.0) {
    c.penetration_m = 0.0;
    return c;
  }
  const double into = -n.dot(velocity_m_s);  // > 0 moving deeper
  double magnitude = wall.stiffness_N_m * c.penetration_m + (into > 0.0 ? wall.damping_N_s_m * into : 0.0);
  c.force_N = magnitude * n;
  c.stored_energy_J = 0.5 * wall.stiffness_N_m * c.penetration_m * c.penetration_m;
  return c;
}

}  // namespace falconry::scenes
