// Fixed-size Eigen types used across the real-time path.
#pragma once

#include <Eigen/Core>

namespace falconry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;

}  // namespace falconry
