#include "engine/passivity_observer.hpp"

#include <algorithm>

#include "core/rotation.hpp"

namespace falconry::engine {

void PassivityObserver::observe(const Vec3& position_m, const Eigen::Quaterniond& orientation) {
  if (has_pose_) {
    step_m_ = position_m - last_position_m_;
    // the turn since the last pose, in the device frame (where the torque is)
    turn_rad_ = rotation_log(orientation * last_orientation_.conjugate());
    energy_.translation_J -= held_force_N_.dot(step_m_);
    energy_.rotation_J -= held_torque_Nm_.dot(turn_rad_);
  } else {
    step_m_.setZero();
    turn_rad_.setZero();
  }
  last_position_m_ = position_m;
  last_orientation_ = orientation;
  has_pose_ = true;
}

double passivity_damper(double deficit_J, const Vec3& step, double period_s, double cap) {
  const double moved = step.squaredNorm();  // |v|^2 T^2
  if (deficit_J <= 0.0 || moved <= 0.0) return 0.0;
  // alpha |v|^2 T = deficit  ->  alpha = deficit T / |v T|^2
  return std::min(cap, deficit_J * period_s / moved);
}

PassivityControl passivity_control(const PassivityObserver& o, double T, double stored_J) {
  PassivityControl c;
  // each channel pays its own deficit: a rotation that generated energy is
  // damped in rotation, not by braking the hand's translation
  c.damping_N_s_m = passivity_damper(stored_J - o.energy().translation_J, o.step_m(), T, kMaxControllerDamping_N_s_m);
  c.damping_Nm_s_rad = passivity_damper(-o.energy().rotation_J, o.turn_rad(), T, kMaxControllerDamping_Nm_s_rad);
  c.wrench.force_N = -c.damping_N_s_m * o.step_m() / T;
  c.wrench.torque_Nm = -c.damping_Nm_s_rad * o.turn_rad() / T;
  return c;
}

}  // namespace falconry::engine
