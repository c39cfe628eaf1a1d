// Safety between a scene's wrench and a device: a non-finite wrench is zero
// output in the same tick and a latched, counted fault; force and torque are
// limited per device; output ramps in at start and after a fault is cleared;
// a loop that stalls for more than a few ticks zeroes the output and ramps in
// again (the devices' own watchdogs, 3 ms on a Falcon and 5 ms on the wrist,
// have already cut their motors while the loop was away).
#pragma once

#include <cstdint>
#include <vector>

#include "core/param_table.hpp"

#include "core/clock.hpp"
#include "core/eigen_types.hpp"

namespace falconry::engine {

struct ForceLimits {
  double max_force_N = 8.9;     // the Falcon's rated force
  double max_torque_Nm = 0.25;  // the wrist's (or stylus') torque; chosen near the wrist's saturation
  Nanos ramp{std::chrono::milliseconds(500)};
  // a period longer than this (and than two nominal periods) is a stall: the
  // loop was away as long as five ticks at 1 kHz, whatever the rate (five
  // periods at 4 kHz, 1.25 ms, a loaded machine's ordinary lateness, restarted
  // the ramp 45 times in 10 s)
  Nanos stall{std::chrono::milliseconds(5)};
};

// the limits a user sets (configuration [safety], presets, the panel)
const std::vector<Param<ForceLimits>>& force_limit_params();

class ForceGuard {
 public:
  explicit ForceGuard(ForceLimits limits = {}) : limits_(limits) {}

  // begins (or restarts) the ramp
  void start(Nanos now);
  // the force to send this tick, for a force-only device without stall detection
  Vec3 filter(const Vec3& force_N, Nanos now);
  // the wrench to send this tick; `period` is the time since the last tick
  // (a stall when longer than ForceLimits::stall and two nominal periods)
  Wrench filter(const Wrench& w, Nanos now, Nanos period, Nanos nominal_period);
  // clears a latched fault; output ramps in again from zero
  void clear_fault(Nanos now);
  // new limits from the next filtered wrench on; a shorter ramp would jump
  // ahead, so it starts again from zero at `now`
  void set_limits(const ForceLimits& limits, Nanos now);
  const ForceLimits& limits() const { return limits_; }

  bool fault_latched() const { return latched_; }
  std::uint64_t non_finite_count() const { return non_finite_; }
  std::uint64_t limited_count() const { return limited_; }
  std::uint64_t stall_count() const { return stalls_; }
  double ramp_factor(Nanos now) const;

 private:
  ForceLimits limits_;
  Nanos ramp_start_{0};
  bool started_ = false;
  bool latched_ = false;
  std::uint64_t non_finite_ = 0;
  std::uint64_t limited_ = 0;
  std::uint64_t stalls_ = 0;
};

// Colgate & Brown (1994), "Factors affecting the Z-width of a haptic display":
// a virtual wall of stiffness K and damping B sampled at period T is passive
// when the physical damping b (device plus hand) satisfies b > K T / 2 + |B|.
struct PassivityCheck {
  double stiffness_N_m = 0.0;  // the K, B and T it was judged for
  double damping_N_s_m = 0.0;
  double period_s = 0.0;
  double physical_damping_N_s_m = 0.0;  // b, as assumed
  double required_damping_N_s_m = 0.0;  // K T / 2 + |B|
  double margin_N_s_m = 0.0;            // b minus that; < 0: may go unstable
  double max_stiffness_N_m = 0.0;       // the K that would just be passive with this B (0: none is, B >= b)
  bool passive() const { return margin_N_s_m > 0.0; }
};

// Colgate and Schenkel (1997): a virtual wall K, B sampled every T is passive
// if b > K T / 2 + |B|, with b the damping of what touches it. b: the hand's,
// assumed (chosen: 4 N s/m, a relaxed grip, the scripted hand's); the
// Falcon's own joint friction adds a few tenths of N s/m (the emulator's
// model: 2e-3 N m s/rad per joint), left out, on the safe side.
inline constexpr double kAssumedHandDamping_N_s_m = 4.0;
PassivityCheck passivity(double stiffness_N_m, double damping_N_s_m, double period_s,
                         double physical_damping_N_s_m = kAssumedHandDamping_N_s_m);
// The bound's stiffness: the largest K passive with damping B, from
// b > K (T/2 + d) + |B| (d: the loop's delay; d = 0 is Colgate and Schenkel's,
// K = 2 (b - |B|) / T); 0 when B alone is over b.
double passive_stiffness_N_m(double physical_damping_N_s_m, double damping_N_s_m, double period_s,
                             double delay_s = 0.0);

}  // namespace falconry::engine
