// The 6-DOF device of seed 001: a Falcon carrying the actuated spherical wrist
// (wrist/wrist_kinematics.hpp), whose centre is the tool point (d6 = 0), so
// the Jacobian is block diagonal (eq. 11): position from the Falcon alone,
// orientation from the wrist alone.
#pragma once

#include <Eigen/Core>

#include "core/eigen_types.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/wrist/wrist_kinematics.hpp"

namespace falconry::devices {

// The wrist centre's offset from the Falcon's end-effector: of_z along z of F
// (the mechanism's z, toward the user). Every use of the offset reads it here.
inline Vec3 wrist_offset_mech_m(const WristParams& p) { return Vec3(0.0, 0.0, p.offset_z_m); }

// The tool point (the wrist centre) in F for the Falcon's end-effector in F.
inline Vec3 wrist_tool_position_m(const WristParams& p, const Vec3& falcon_mech_m) {
  return falcon_mech_m + wrist_offset_mech_m(p);
}
// The same in device frames: the tool point for the Falcon's grip, and back.
inline Vec3 tool_from_falcon_m(const WristParams& p, const Vec3& falcon_device_m) {
  return falcon_device_m + mechanism_vector_to_device(wrist_offset_mech_m(p));
}
inline Vec3 falcon_from_tool_m(const WristParams& p, const Vec3& tool_device_m) {
  return tool_device_m - mechanism_vector_to_device(wrist_offset_mech_m(p));
}
// The tool point's home, device frame: where it is with the Falcon at its
// workspace centre. The device's sample measures the tool from here (the
// offset is a translation, so the tool moves as the Falcon's grip does), so
// a scene's origin is the middle of the device's reach, as with one Falcon
// and the stylus: measured from the Falcon's centre the tool rested 35 mm
// toward the user, and a hand aiming it at the origin held the Falcon near
// its back stop, out of reach of the wall 20 mm in.
inline Vec3 tool_home_device_m(const WristParams& p) { return tool_from_falcon_m(p, Vec3::Zero()); }

// The wrist's orientation as the composite device reports it: in the device
// frame (x toward the user, y right, z up), identity at the home pose.
Mat3 wrist_orientation(const WristParams& p, const Vec3& q_rad);
// and back: the frame-F rotation R(q) that wrist_orientation turns into `device_R`
Mat3 wrist_rotation_for(const WristParams& p, const Mat3& device_R);

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Eq. (11): [J_NF 0; 0 J_SW_omega], mapping (theta_falcon, q_wrist) rates to (v, omega).
Mat6 block_jacobian(const Mat3& falcon_dx_dtheta, const Mat3& wrist_j);

}  // namespace falconry::devices
