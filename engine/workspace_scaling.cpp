#include "engine/workspace_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace falconry::engine {

RotationScaling::RotationScaling(RotationScalingParams params, const Eigen::Quaterniond& home)
    : params_(params), home_(home.normalized()), reference_(home.normalized()) {}

double RotationScaling::gain(double angle) const {
  if (params_.law == RotationScalingParams::Law::constant) return params_.k;
  const double over = std::max(0.0, angle - params_.threshold_rad);
  return std::min(params_.k_max, 1.0 + params_.gain_per_rad2 * over * over);
}

Eigen::Quaterniond RotationScaling::scale(const Eigen::Quaterniond& q) const {
  Eigen::Quaterniond relative = q.normalized() * home_.conjugate();
  if (relative.w() < 0) relative.coeffs() = -relative.coeffs();
  const double angle = 2.0 * std::atan2(relative.vec().norm(), relative.w());
  return (quaternion_power(relative, gain(angle)) * reference_).normalized();
}

void RotationScaling::rehome(const Eigen::Quaterniond& q) {
  reference_ = scale(q);
  home_ = q.normalized();
}

}  // namespace falconry::engine
