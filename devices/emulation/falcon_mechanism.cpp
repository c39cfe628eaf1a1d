#include "devices/emulation/falcon_mechanism.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace falconry::devices {

FalconMechanism::FalconMechanism(const FalconModel& model, const MechanismParams& params,
                                 const Vec3& start_mech_m)
    : model_(model), params_(params) {
  FalconIk ik;
  if (inverse_kinematics(model_, start_mech_m, ik) != IkStatus::ok) {
    throw std::invalid_argument("emulated Falcon: start position is outside the workspace");
  }
  theta_ = ik.theta_rad;
  fk_.position_m = start_mech_m;
  fk_.warm = true;
  update_kinematics();
}

void FalconMechanism::update_kinematics() {
  const FkResult fk = forward_kinematics(model_, theta_, fk_);
  if (fk.status == FkStatus::converged) {
    position_ = fk.position_m;
    J_ = fk.dx_dtheta;
  } else {
    // keep the last Jacobian for the dynamics; the pose is re-solved next substep
    ++fk_failures_;
  }
}

void FalconMechanism::advance(Nanos t, Nanos dt, const Vec3& motor_torque_Nm, GripActor* actor) {
  constexpr double deg = std::numbers::pi / 180.0;
  const Vec3 gravity_mech(0.0, -params_.gravity_m_s2, 0.0);
  Nanos done{0};
  while (done < dt) {
    const Nanos step = std::min(params_.substep, dt - done);
    const double h = to_seconds(step);
    const Vec3 v = J_ * omega_;
    actor_force_ = actor ? actor->force_mech_N(t + done, position_, v) : Vec3::Zero();
    const Vec3 grip_force = actor_force_ + params_.effector_mass_kg * gravity_mech;

    Vec3 tau = motor_torque_Nm + J_.transpose() * grip_force - params_.viscous_Nm_s * omega_;
    for (int i = 0; i < 3; ++i) {
      tau[i] -= params_.coulomb_Nm * std::tanh(omega_[i] / params_.coulomb_smoothing_rad_s);
      const double below = model_.geometry().arm_travel_min_deg * deg - theta_[i];
      const double above = theta_[i] - model_.geometry().arm_travel_max_deg * deg;
      if (below > 0) tau[i] += params_.stop_stiffness_Nm_rad * below - params_.stop_damping_Nm_s * omega_[i];
      if (above > 0) tau[i] -= params_.stop_stiffness_Nm_rad * above + params_.stop_damping_Nm_s * omega_[i];
    }
    // joint-space inertia: the joints' own plus the grip mass seen through J
    const Mat3 M = params_.joint_inertia_kg_m2 * Mat3::Identity() + params_.effector_mass_kg * J_.transpose() * J_;
    omega_ += h * M.ldlt().solve(tau);  // semi-implicit Euler
    theta_ += h * omega_;
    update_kinematics();
    done += step;
  }
}

}  // namespace falconry::devices
