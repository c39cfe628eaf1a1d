#include "core/rotation.hpp"

namespace falconry {

Vec3 rotation_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();  // small angle: log ~ 2 v
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

Eigen::Quaterniond rotation_exp(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

Eigen::Quaterniond quaternion_power(const Eigen::Quaterniond& q_in, double k) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  const double half_angle = std::atan2(s, q.w());
  if (s < 1e-15) return Eigen::Quaterniond::Identity();
  const Vec3 axis = q.vec() / s;
  const double h = k * half_angle;
  return Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * h, axis));
}

}  // namespace falconry
