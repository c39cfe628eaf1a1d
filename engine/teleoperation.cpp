#include "engine/teleoperation.hpp"

#include <cmath>

namespace falconry::engine {

void AdmittanceController::reset(const Vec3& x_m, const Eigen::Quaterniond& q_m) {
  x_ = x_m;
  v_.setZero();
  q_ = q_m.normalized();
  w_.setZero();
}

void AdmittanceController::step(const Vec3& x_m, const Eigen::Quaterniond& q_m, const Vec3& force_N,
                                const Vec3& torque_Nm, double dt) {
  // backward Euler: v+ = (M v + dt (F - K (x - x_m))) / (M + dt B + dt^2 K), x+ = x + dt v+
  const double M = params_.mass.force, B = params_.damping.force, K = params_.stiffness.force;
  v_ = (M * v_ + dt * (force_N - K * (x_ - x_m))) / (M + dt * B + dt * dt * K);
  x_ += dt * v_;
  // the same on the orientation error e = log(q_c q_m^-1), with e+ ~ e + dt w+
  const double I = params_.mass.moment, Br = params_.damping.moment, Kr = params_.stiffness.moment;
  const Vec3 e = rotation_log(q_ * q_m.conjugate());
  w_ = (I * w_ + dt * (torque_Nm - Kr * e)) / (I + dt * Br + dt * dt * Kr);
  q_ = (rotation_exp(dt * w_) * q_).normalized();
}

CouplingGains coupling_preset_uncoupled() { return CouplingGains{{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}}; }

CouplingGains coupling_preset_coupled() {
  // seed 000, Table 1: coupling damping <5.0, 1.2>, stiffness <170.0, 4.0>
  // on the slave; the master's damper: see the needle's coupling.master_damping_*
  return CouplingGains{{170.0, 4.0}, {5.0, 1.2}, {5.0, 0.0}};
}

CouplingWrench coupling(const CouplingGains& g, const Vec3& x_master, const Vec3& v_master, const Vec3& x_slave,
                        const Vec3& v_slave, const Eigen::Quaterniond& q_master, const Vec3& w_master,
                        const Eigen::Quaterniond& q_slave, const Vec3& w_slave) {
  CouplingWrench c;
  const Vec3 spring = g.stiffness.force * (x_master - x_slave), dv = v_master - v_slave;
  const Vec3 twist = g.stiffness.moment * rotation_log(q_master * q_slave.conjugate()), dw = w_master - w_slave;
  c.master_force_N = -(spring + g.displayed_damping.force * dv);
  c.master_torque_Nm = -(twist + g.displayed_damping.moment * dw);
  c.slave_force_N = spring + g.damping.force * dv;
  c.slave_torque_Nm = twist + g.damping.moment * dw;
  return c;
}

}  // namespace falconry::engine
