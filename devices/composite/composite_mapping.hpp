// One tick of each composite device's mapping, from joint angles to pose and
// from a wrench to motor commands, as the haptic loop runs it. Holds the
// warm-start state of the forward kinematics; allocates nothing per tick.
#pragma once

#include <array>

#include "devices/composite/dual_falcon.hpp"
#include "devices/falcon/falcon_kinematics.hpp"
#include "devices/falcon/falcon_model.hpp"
#include "devices/composite/falcon_wrist.hpp"

namespace falconry::devices {

// 5-DOF: two FKs, the stylus pose, the wrench distribution, two J^T.
class DualFalconMapping {
 public:
  DualFalconMapping(const FalconModel& model, const DualFalconGeometry& geometry) : model_(model), geometry_(geometry) {}

  // false when either Falcon's forward kinematics failed (the pose is not updated)
  bool update(const std::array<Vec3, 2>& theta_rad);
  // the same from Falcons already solved (drivers that ran their own FK):
  // each grip in its device frame and its forward Jacobian (mechanism frame)
  void set_falcons(const std::array<Vec3, 2>& falcon_p_m, const std::array<Mat3, 2>& dx_dtheta);
  // a wrench at the handle, composite frame, to each Falcon's motor commands
  const DualMotorCommands& render(const Vec3& force_N, const Vec3& torque_Nm);

  const StylusPose& pose() const { return pose_; }
  const StylusWrench& wrench() const { return wrench_; }
  const std::array<Vec3, 2>& falcon_positions_m() const { return p_; }
  // each Falcon's force (its device frame) of the last render, before saturation
  const std::array<Vec3, 2>& falcon_forces_N() const { return forces_; }

 private:
  const FalconModel& model_;
  DualFalconGeometry geometry_;
  std::array<FalconFkState, 2> fk_{};
  std::array<Mat3, 2> J_{Mat3::Zero(), Mat3::Zero()};
  std::array<Vec3, 2> p_{Vec3::Zero(), Vec3::Zero()};
  std::array<Vec3, 2> forces_{Vec3::Zero(), Vec3::Zero()};
  StylusPose pose_;
  StylusWrench wrench_;
  DualMotorCommands commands_;
};

// 6-DOF: FK, the wrist's rotation and Jacobian, both blocks of eq. (11).
class FalconWristMapping {
 public:
  FalconWristMapping(const FalconModel& model, const WristParams& wrist) : model_(model), wrist_(wrist) {}

  // false when the Falcon's forward kinematics failed (the pose is not updated)
  bool update(const Vec3& falcon_theta_rad, const Vec3& wrist_q_rad);
  // the same from a Falcon already solved (a driver that ran its own FK): its
  // end-effector in F and its forward Jacobian
  void set_falcon(const Vec3& falcon_mech_m, const Mat3& falcon_dx_dtheta, const Vec3& wrist_q_rad);
  // force and torque at the tool point, in the seed's frame F
  void render(const Vec3& force_N, const Vec3& torque_Nm);

  const Vec3& tool_position_m() const { return tool_; }  // frame F
  Vec3 tool_position_device_m() const { return mechanism_to_device(model_, tool_); }
  const Mat3& rotation() const { return R_; }  // frame F
  // device frame, identity at the wrist's home pose
  Mat3 orientation() const { return wrist_orientation(wrist_, q_); }
  const MotorCommands& falcon_commands() const { return falcon_commands_; }
  const Vec3& falcon_torques_Nm() const { return falcon_torques_; }  // after saturation
  const Vec3& wrist_joint_torques_Nm() const { return wrist_torques_; }  // asked, before the motors' limit
  const WristCurrents& wrist_currents_A() const { return currents_; }

 private:
  const FalconModel& model_;
  WristParams wrist_;
  FalconFkState fk_{};
  Mat3 J_falcon_ = Mat3::Zero();
  Mat3 J_wrist_ = Mat3::Zero();
  Mat3 R_ = Mat3::Identity();
  Vec3 q_ = Vec3::Zero();
  Vec3 tool_ = Vec3::Zero();
  MotorCommands falcon_commands_{};
  Vec3 falcon_torques_ = Vec3::Zero();
  Vec3 wrist_torques_ = Vec3::Zero();
  WristCurrents currents_{};
};

}  // namespace falconry::devices
