// The controllers of seed 000, section 5: the admittance controller that
// turns the master's scaled pose and the measured force into the slave's
// reference, and the master/slave spring-damper coupling. Translation and
// rotation alike; orientations are quaternions, errors their logarithm.
#pragma once

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"
#include "core/rotation.hpp"

namespace falconry::engine {

// <force, moment> pairs as in Table 1.
struct Gains {
  double force = 0.0;
  double moment = 0.0;
};

// M x_c'' + B x_c' + K (x_c - x_m) = F_in, and I w' + B_r w + K_r log(q_c q_m^-1) = tau_in.
//
// Table 1 gives B and K but no mass. Chosen: M = 1 kg and I = 0.01 kg m^2.
// With B = 30, K = 160 that is wn = 12.6 rad/s, damping ratio 1.19; with
// B = 1.2, K = 5 it is wn = 22 rad/s, ratio 2.7: both overdamped, slow enough
// for a slave arm to follow (time constants ~0.1 s), and mass-like to the hand.
// Discretised by implicit (backward) Euler, which is stable for every positive
// M, B, K and any step: at 1 kHz the poles sit at 0.993 and 0.977 (translation)
// and 0.996 and 0.896 (rotation), all real and inside the unit circle.
struct AdmittanceParams {
  Gains damping{30.0, 1.2};    // Table 1, controller
  Gains stiffness{160.0, 5.0};  // Table 1, controller
  Gains mass{1.0, 0.01};        // chosen
};

class AdmittanceController {
 public:
  explicit AdmittanceController(AdmittanceParams params = {}) : params_(params) {}

  void reset(const Vec3& x_m, const Eigen::Quaterniond& q_m);
  // one step of dt with the master reference (x_m, q_m) and the input wrench
  void step(const Vec3& x_m, const Eigen::Quaterniond& q_m, const Vec3& force_N, const Vec3& torque_Nm, double dt);

  const Vec3& position_m() const { return x_; }
  const Vec3& velocity_m_s() const { return v_; }
  const Eigen::Quaterniond& orientation() const { return q_; }
  const Vec3& angular_velocity_rad_s() const { return w_; }
  const AdmittanceParams& params() const { return params_; }
  void set_params(const AdmittanceParams& p) { params_ = p; }

 private:
  AdmittanceParams params_;
  Vec3 x_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Vec3 w_ = Vec3::Zero();
};

struct CouplingGains {
  Gains stiffness;
  Gains damping;            // on the slave's side: into its admittance
  Gains displayed_damping;  // on the master's side: what the device renders of the damper
};

// Table 1's two schemes as named presets. Uncoupled: no spring between master
// and slave. Coupled: the coupling gains of Table 1.
CouplingGains coupling_preset_uncoupled();
CouplingGains coupling_preset_coupled();

struct CouplingWrench {
  Vec3 master_force_N = Vec3::Zero();
  Vec3 master_torque_Nm = Vec3::Zero();
  Vec3 slave_force_N = Vec3::Zero();  // minus the master's, but for the dampers' difference
  Vec3 slave_torque_Nm = Vec3::Zero();
};

// With x_e = x_master - x_slave and v_e its rate, the spring-damper
// K_c x_e + B_c v_e (seed 000 eq. for F_master) acts on the two sides with
// opposite signs. The sign the paper leaves open is fixed so the coupling
// pulls the two together: the master feels -(K_c x_e + B_c v_e) and the
// slave's admittance input receives +(K_c x_e + B_c v_e).
// Rotation: the same on log(q_master q_slave^-1) and the angular velocity difference.
// The master's damper is its own gain (displayed_damping): B_c on the
// master's differentiated, k-scaled rate is more than a device renders at
// its loop rate (see the needle's coupling.master_damping_* parameters). A
// spring on both sides and a damper on one, or a smaller one on the
// master's, is still passive: the difference only dissipates.
CouplingWrench coupling(const CouplingGains& g, const Vec3& x_master, const Vec3& v_master, const Vec3& x_slave,
                        const Vec3& v_slave, const Eigen::Quaterniond& q_master, const Vec3& w_master,
                        const Eigen::Quaterniond& q_slave, const Vec3& w_slave);

}  // namespace falconry::engine
