#include "devices/wrist/wrist_kinematics.hpp"

#include <cmath>

namespace falconry::devices {

namespace {
// the rotation part of a DH link with a = d = 0: Rz(theta) Rx(alpha), alpha = +-90 or 0
Mat3 dh_rotation(double theta, int alpha_deg) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 R;
  switch (alpha_deg) {
    case 90: R << c, 0, s, s, 0, -c, 0, 1, 0; break;    // eq. (12)
    case -90: R << c, 0, -s, s, 0, c, 0, -1, 0; break;  // eq. (13)
    default: R << c, -s, 0, s, c, 0, 0, 0, 1; break;    // eq. (14)
  }
  return R;
}
}  // namespace

Mat3 falcon_R_wrist_base() {
  Mat3 R;
  R << 1, 0, 0,
       0, 0, 1,
       0, -1, 0;
  return R;
}

Mat3 wrist_rotation(const Vec3& q) {
  // seed 001 Table 1 via eqs. (12)-(14): alpha4 = +90, alpha5 = -90, alpha6 = 0
  return falcon_R_wrist_base() * dh_rotation(q[0], 90) * dh_rotation(q[1], -90) * dh_rotation(q[2], 0);
}

Mat3 wrist_jacobian(const Vec3& q) {
  // columns: the joint axes z_c, z_4, z_5 in F (seed 001, eq. 17)
  const double s4 = std::sin(q[0]), c4 = std::cos(q[0]), s5 = std::sin(q[1]), c5 = std::cos(q[1]);
  Mat3 J;
  J << 0, s4, -c4 * s5,
       1, 0, c5,
       0, c4, s4 * s5;
  return J;
}

WristCurrents wrist_currents(const WristParams& p, const Vec3& joint_torque_Nm) {
  WristCurrents out;
  if (!joint_torque_Nm.allFinite()) return out;
  // joint torque = gear ratio x efficiency x torque constant x current
  const double Nm_per_A = p.gear_ratio * p.gear_efficiency * p.torque_constant_Nm_A;
  const Vec3 wanted = joint_torque_Nm / Nm_per_A;
  const double peak = wanted.cwiseAbs().maxCoeff();
  if (peak > p.max_current_A) {
    out.scale = p.max_current_A / peak;
    out.saturated = true;
  }
  out.current_A = out.scale * wanted;
  out.torque_Nm = out.scale * joint_torque_Nm;
  return out;
}

}  // namespace falconry::devices
