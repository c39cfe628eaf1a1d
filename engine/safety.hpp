// Safety between a scene's wrench and a device: a non-finite force is zero
// output in the same tick and a latched, counted fault; the force is limited
// per device; it ramps in at start and after a fault is cleared.
#pragma once

#include <cstdint>

#include "devices/clock.hpp"
#include "devices/eigen_types.hpp"

namespace falconry::engine {

struct ForceLimits {
  double max_force_N = 8.9;  // the Falcon's rated force
  Nanos ramp{std::chrono::milliseconds(500)};
};

class ForceGuard {
 public:
  explicit ForceGuard(ForceLimits limits = {}) : limits_(limits) {}

  // begins (or restarts) the ramp
  void start(Nanos now);
  // the force to send this tick
  Vec3 filter(const Vec3& force_N, Nanos now);
  // clears a latched fault; output ramps in again from zero
  void clear_fault(Nanos now);

  bool fault_latched() const { return latched_; }
  std::uint64_t non_finite_count() const { return non_finite_; }
  std::uint64_t limited_count() const { return limited_; }
  double ramp_factor(Nanos now) const;

 private:
  ForceLimits limits_;
  Nanos ramp_start_{0};
  bool started_ = false;
  bool latched_ = false;
  std::uint64_t non_finite_ = 0;
  std::uint64_t limited_ = 0;
};

}  // namespace falconry::engine
