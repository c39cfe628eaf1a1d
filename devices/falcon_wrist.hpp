// The 6-DOF device of seed 001: a Falcon carrying an actuated spherical wrist
// whose centre is the tool point (d6 = 0), so the Jacobian is block diagonal
// (eq. 11): position from the Falcon alone, orientation from the wrist alone.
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

// The wrist's orientation as the composite device reports it: in the device
// frame (x toward the user, y right, z up), identity at the home pose.
Mat3 wrist_orientation(const WristParams& p, const Vec3& q_rad);
// and back: the frame-F rotation R(q) that wrist_orientation turns into `device_R`
Mat3 wrist_rotation_for(const WristParams& p, const Mat3& device_R);

// J_SW_omega, eq. (17): angular velocity in F = J q_dot.
Mat3 wrist_jacobian(const Vec3& q_rad);

// The tool point (the wrist centre) in F for the Falcon's end-effector in F.
inline Vec3 wrist_tool_position_m(const WristParams& p, const Vec3& falcon_mech_m) {
  return falcon_mech_m + Vec3(0.0, 0.0, p.offset_z_m);
}

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Eq. (11): [J_NF 0; 0 J_SW_omega], mapping (theta_falcon, q_wrist) rates to (v, omega).
Mat6 block_jacobian(const Mat3& falcon_dx_dtheta, const Mat3& wrist_j);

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
