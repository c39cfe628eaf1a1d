#include "devices/composite/falcon_wrist.hpp"

namespace falconry::devices {

Mat3 wrist_orientation(const WristParams& p, const Vec3& q_rad) {
  const Mat3 m = device_R_mechanism();
  return m * wrist_rotation(q_rad) * wrist_rotation(p.home_rad).transpose() * m.transpose();
}

Mat3 wrist_rotation_for(const WristParams& p, const Mat3& device_R) {
  const Mat3 m = device_R_mechanism();
  return m.transpose() * device_R * m * wrist_rotation(p.home_rad);
}

Mat6 block_jacobian(const Mat3& falcon_dx_dtheta, const Mat3& wrist_j) {
  Mat6 J = Mat6::Zero();
  J.topLeftCorner<3, 3>() = falcon_dx_dtheta;
  J.bottomRightCorner<3, 3>() = wrist_j;
  return J;
}

}  // namespace falconry::devices
