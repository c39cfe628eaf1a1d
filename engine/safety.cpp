#include "engine/safety.hpp"

#include <algorithm>
#include <cmath>

namespace falconry::engine {

const std::vector<Param<ForceLimits>>& force_limit_params() {
  static const std::vector<Param<ForceLimits>> table = {
      {{"max_force_N", "force limit", "N", 0.0, 20.0, Origin::chosen,
        "the Falcon's rated force (8.9 N); the bound is above any Falcon's rating, so a typo is caught"},
       FALCONRY_FIELD(ForceLimits, max_force_N)},
      {{"max_torque_Nm", "torque limit", "N m", 0.0, 2.0, Origin::chosen,
        "of the multi-DOF devices: near the wrist's saturation"},
       FALCONRY_FIELD(ForceLimits, max_torque_Nm)},
      {{"ramp_s", "ramp-in", "s", 0.0, 10.0, Origin::chosen, "forces ramp in over this time at start and after a fault"},
       [](const ForceLimits& l) { return to_seconds(l.ramp); },
       [](ForceLimits& l, double s) { l.ramp = from_seconds(s); }},
  };
  return table;
}

void ForceGuard::start(Nanos now) {
  ramp_start_ = now;
  started_ = true;
}

void ForceGuard::set_limits(const ForceLimits& limits, Nanos now) {
  const bool shorter = limits.ramp < limits_.ramp;
  limits_ = limits;
  if (shorter && started_) start(now);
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
  // a force-only device: the same guard, with no period to judge a stall by
  return filter(Wrench{force_N, Vec3::Zero()}, now, Nanos{0}, Nanos{1}).force_N;
}

Wrench ForceGuard::filter(const Wrench& w, Nanos now, Nanos period, Nanos nominal_period) {
  if (started_ && period > std::max(limits_.stall, 2 * nominal_period)) {
    ++stalls_;
    start(now);  // ramp in again from zero
  }
  if (!w.force_N.allFinite() || !w.torque_Nm.allFinite()) {
    ++non_finite_;
    latched_ = true;
  }
  if (latched_ || !started_) return Wrench{};
  Wrench out = w;
  const double f = out.force_N.norm(), t = out.torque_Nm.norm();
  if (f > limits_.max_force_N) out.force_N *= limits_.max_force_N / f;
  if (t > limits_.max_torque_Nm) out.torque_Nm *= limits_.max_torque_Nm / t;
  if (f > limits_.max_force_N || t > limits_.max_torque_Nm) ++limited_;
  const double ramp = ramp_factor(now);
  out.force_N *= ramp;
  out.torque_Nm *= ramp;
  return out;
}

PassivityCheck passivity(double K, double B, double T, double b) {
  PassivityCheck c;
  c.stiffness_N_m = K;
  c.damping_N_s_m = B;
  c.period_s = T;
  c.physical_damping_N_s_m = b;
  c.required_damping_N_s_m = 0.5 * K * T + std::abs(B);
  c.margin_N_s_m = b - c.required_damping_N_s_m;
  c.max_stiffness_N_m = passive_stiffness_N_m(b, B, T);
  return c;
}

double passive_stiffness_N_m(double b, double B, double T, double d) {
  return std::max(0.0, (b - std::abs(B)) / (0.5 * T + d));
}

}  // namespace falconry::engine
