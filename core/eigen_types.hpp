// Fixed-size Eigen types used across the real-time path, and the wrench.
#pragma once

#include <Eigen/Core>

namespace falconry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;

// a force and a torque about a stated point, in a stated frame
struct Wrench {
  Vec3 force_N = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();
};

}  // namespace falconry
