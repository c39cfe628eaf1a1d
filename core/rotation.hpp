// Rotation helpers every layer uses: the rotation vector of a quaternion and
// back (log and exp), a quaternion's power along the shorter arc (seed 000's
// rotation scaling), and the shortest rotation between two directions.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"

namespace falconry {

// The rotation vector of q (axis times angle, the shorter way round).
Vec3 rotation_log(const Eigen::Quaterniond& q);
Eigen::Quaterniond rotation_exp(const Vec3& v);

// q^k along the shorter arc (q and -q are the same rotation).
Eigen::Quaterniond quaternion_power(const Eigen::Quaterniond& q, double k);

// The shortest rotation that turns one direction into another: what Eigen's
// Quaternion::FromTwoVectors gives, without the JacobiSVD it instantiates for
// the opposite-directions case (that SVD alone cost every file using it about
// ten seconds of compile time).

template <typename Scalar>
Eigen::Quaternion<Scalar> rotation_between(const Eigen::Matrix<Scalar, 3, 1>& from,
                                           const Eigen::Matrix<Scalar, 3, 1>& to) {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  const V a = from.normalized(), b = to.normalized();
  const Scalar c = a.dot(b);
  if (c < Scalar(-1) + Scalar(1e-6)) {
    // opposite: half a turn about any axis square to both
    V axis = a.cross(V::UnitX());
    if (axis.squaredNorm() < Scalar(1e-6)) axis = a.cross(V::UnitY());
    axis.normalize();
    return Eigen::Quaternion<Scalar>(Scalar(0), axis.x(), axis.y(), axis.z());
  }
  // q = (1 + c, a x b) normalised: half the angle between them, about a x b
  const V v = a.cross(b);
  const Scalar s = std::sqrt(Scalar(2) * (Scalar(1) + c));
  return Eigen::Quaternion<Scalar>(Scalar(0.5) * s, v.x() / s, v.y() / s, v.z() / s);
}

}  // namespace falconry
