#include "devices/composite/composite_mapping.hpp"

namespace falconry::devices {

bool DualFalconMapping::update(const std::array<Vec3, 2>& theta_rad) {
  std::array<Vec3, 2> p;
  std::array<Mat3, 2> J;
  for (int i = 0; i < 2; ++i) {
    const FkResult fk = forward_kinematics(model_, theta_rad[i], fk_[i]);
    if (fk.status != FkStatus::converged) return false;
    J[i] = fk.dx_dtheta;
    p[i] = mechanism_to_device(model_, fk.position_m);
  }
  set_falcons(p, J);
  return true;
}

void DualFalconMapping::set_falcons(const std::array<Vec3, 2>& falcon_p_m, const std::array<Mat3, 2>& dx_dtheta) {
  p_ = falcon_p_m;
  J_ = dx_dtheta;
  pose_ = stylus_pose(geometry_, p_[0], p_[1]);
}

const DualMotorCommands& DualFalconMapping::render(const Vec3& force_N, const Vec3& torque_Nm) {
  wrench_ = distribute_wrench(geometry_, pose_, force_N, torque_Nm);
  forces_ = wrench_.falcon_forces_N;
  commands_ = dual_motor_commands(J_, forces_);
  return commands_;
}

bool FalconWristMapping::update(const Vec3& falcon_theta_rad, const Vec3& wrist_q_rad) {
  const FkResult fk = forward_kinematics(model_, falcon_theta_rad, fk_);
  if (fk.status != FkStatus::converged) return false;
  set_falcon(fk.position_m, fk.dx_dtheta, wrist_q_rad);
  return true;
}

void FalconWristMapping::set_falcon(const Vec3& falcon_mech_m, const Mat3& falcon_dx_dtheta, const Vec3& wrist_q_rad) {
  J_falcon_ = falcon_dx_dtheta;
  tool_ = wrist_tool_position_m(wrist_, falcon_mech_m);
  q_ = wrist_q_rad;
  R_ = wrist_rotation(wrist_q_rad);
  J_wrist_ = wrist_jacobian(wrist_q_rad);
}

void FalconWristMapping::render(const Vec3& force_N, const Vec3& torque_Nm) {
  // eq. (11): the blocks map separately, force through the Falcon, torque through the wrist
  const Vec3 falcon = joint_torques_Nm(J_falcon_, force_N);
  falcon_commands_ = motor_commands(falcon);
  falcon_torques_ = falcon_commands_.scale * falcon;
  wrist_torques_ = J_wrist_.transpose() * torque_Nm;
  currents_ = wrist_currents(wrist_, wrist_torques_);
}

}  // namespace falconry::devices
