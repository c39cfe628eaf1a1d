#include "engine/safety.hpp"

#include <algorithm>

namespace falconry::engine {

void ForceGuard::start(Nanos now) {
  ramp_start_ = now;
  started_ = true;
}

void ForceGuard::clear_fault(Nanos now) {
  latched_ = false;
  start(now);
}

double ForceGuard::ramp_factor(Nanos now) const {
  if (!started_) return 0.0;
  if (limits_.ramp.count() <= 0) return 1.0;
  return std::clamp(to_seconds(now - ramp_start_) / to_seconds(limits_.ramp), 0.0, 1.0);
}

Vec3 ForceGuard::filter(const Vec3& force_N, Nanos now) {
  if (!force_N.allFinite()) {
    ++non_finite_;
    latched_ = true;
  }
  if (latched_ || !started_) return Vec3::Zero();
  Vec3 f = force_N;
  const double norm = f.norm();
  if (norm > limits_.max_force_N) {
    f *= limits_.max_force_N / norm;
    ++limited_;
  }
  return ramp_factor(now) * f;
}

}  // namespace falconry::engine
