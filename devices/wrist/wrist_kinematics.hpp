// The actuated spherical wrist of seed 001: its joints' rotation (eqs. 12-16),
// its Jacobian (eq. 17), and its motors (gear, torque constant, current
// limit, encoder). How it sits on a Falcon is composite/falcon_wrist.hpp.
//
// Frame F is the seed's: the Falcon's axes (libnifalcon's mechanism frame: x
// right, y up, z toward the user), origin at the Falcon's base. Every rotation
// and Jacobian here is in F, so it can be set beside eqs. (16)-(17).
#pragma once

#include <Eigen/Core>

#include "core/eigen_types.hpp"

namespace falconry::devices {

// Motor and gearing of one wrist joint, and the wrist's mounting.
struct WristParams {
  double offset_z_m = 0.035;        // of_z: wrist centre past the Falcon's end-effector, along z of F
  double gear_ratio = 19.0;         // motor turns per joint turn
  double torque_constant_Nm_A = 0.0115;
  double gear_efficiency = 0.8;
  double max_current_A = 1.5;       // per motor
  double counts_per_motor_rev = 2048.0;  // 512-line encoder, quadrature
  Vec3 joint_min_rad = Vec3::Constant(-2.0);
  Vec3 joint_max_rad = Vec3::Constant(2.0);
  // The handle's working pose (chosen): at q = 0 joints 4 and 6 are aligned
  // (a spherical wrist's singularity) and no torque about the device's y can
  // be rendered; at q5 = 0.9 rad the Jacobian's smallest singular value is
  // sqrt(1 - cos 0.9) = 0.62 (its columns are unit joint axes, z4 . z6 =
  // cos q5). The device reports identity orientation here.
  Vec3 home_rad = Vec3(0.0, 0.9, 0.0);
};

// R(F A_c) of eq. (15) with the errata: [[1,0,0],[0,0,1],[0,-1,0]].
Mat3 falcon_R_wrist_base();

// F_R_6 = R(F A_c) R(c A_4) R(4 A_5) R(5 A_6), eqs. (12)-(15); q = (q4, q5, q6).
Mat3 wrist_rotation(const Vec3& q_rad);

// J_SW_omega, eq. (17): angular velocity in F = J q_dot.
Mat3 wrist_jacobian(const Vec3& q_rad);

struct WristCurrents {
  Vec3 torque_Nm = Vec3::Zero();  // joint torques after saturation
  Vec3 current_A = Vec3::Zero();
  double scale = 1.0;             // < 1 when a motor hit its current limit: all three scaled
  bool saturated = false;
};

// Joint torque -> motor current through the gear and torque constant; when any
// motor would exceed its limit, all three are scaled together.
WristCurrents wrist_currents(const WristParams& p, const Vec3& joint_torque_Nm);

// Joint angle from the motor encoder (counts from the index at joint angle 0).
inline double wrist_angle_rad(const WristParams& p, double counts) {
  return counts * 2.0 * M_PI / (p.counts_per_motor_rev * p.gear_ratio);
}

}  // namespace falconry::devices
