#include "devices/emulation/scripted_hand.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace falconry::devices {

ScriptedHand::ScriptedHand(const FalconModel& model, HandTrajectory trajectory, Nanos start, HandParams params)
    : model_(model), trajectory_(std::move(trajectory)), start_(start), params_(params) {}

Vec3 ScriptedHand::target_m(Nanos t) const { return trajectory_(to_seconds(t - start_)); }

Vec3 ScriptedHand::force_mech_N(Nanos t, const Vec3& position_mech_m, const Vec3& velocity_mech_m_s) {
  const Vec3 p = mechanism_to_device(model_, position_mech_m);
  const Vec3 v = mechanism_vector_to_device(velocity_mech_m_s);
  Vec3 f = params_.stiffness_N_m * (target_m(t) - p) - params_.damping_N_s_m * v;
  if (strength_) f *= std::clamp(strength_(to_seconds(t - start_)), 0.0, 1.0);
  const double norm = f.norm();
  if (norm > params_.max_force_N) f *= params_.max_force_N / norm;
  last_force_N_ = f;
  return device_vector_to_mechanism(f);
}

HandTrajectory homing_stroke_then(HandTrajectory after, double duration_s) {
  return [after = std::move(after), duration_s](double t) -> Vec3 {
    if (t >= duration_s) return after(t - duration_s);
    // out to +45 mm (toward the user), in to -45 mm, back to 0: one cosine-shaped stroke
    const double phase = t / duration_s;
    const double x = 0.045 * std::sin(2.0 * std::numbers::pi * phase);
    return Vec3(x, 0.0, 0.0);
  };
}

HandTrajectory exploring_circle(double radius_m, double period_s, double push_depth_m) {
  return [=](double t) -> Vec3 {
    const double w = 2.0 * std::numbers::pi / period_s;
    const double push = 0.5 * push_depth_m * (1.0 - std::cos(w * t));
    return Vec3(-push, radius_m * std::sin(w * t), radius_m * std::cos(w * t) - radius_m);
  };
}

}  // namespace falconry::devices
