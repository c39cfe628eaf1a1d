// A virtual wall: the classic first haptic scene. A plane in the device frame,
// a spring-damper pushing out along its normal when the grip is behind it, and
// nothing in front. Damping acts only while in contact and only against motion
// into the wall, so leaving it never feels sticky.
#pragma once

#include "core/eigen_types.hpp"

namespace falconry::scenes {

struct VirtualWallParams {
  Vec3 normal = Vec3::UnitX();       // points out of the wall, into free space (toward the user)
  double offset_m = -0.02;           // the plane is {p : normal . p = offset}
  double stiffness_N_m = 2000.0;     // under CHAI3D's 3000 N/m rating for a Falcon at 1 kHz
  double damping_N_s_m = 2.0;
};

struct WallContact {
  Vec3 force_N = Vec3::Zero();
  double penetration_m = 0.0;  // > 0 inside the wall
  double stored_energy_J = 0.0;  // the spring's, K p^2 / 2
};

WallContact wall_force(const VirtualWallParams& wall, const Vec3& position_m, const Vec3& velocity_m_s);

}  // namespace falconry::scenes
