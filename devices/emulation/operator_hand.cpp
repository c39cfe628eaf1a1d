#include "devices/emulation/operator_hand.hpp"

#include <cmath>

#include "devices/falcon/falcon_model.hpp"
#include "devices/emulation/scripted_hand.hpp"
#include "core/rotation.hpp"

namespace falconry::devices {

PoseTrajectory exploring_pose(double push_depth_m) {
  const HandTrajectory circle = exploring_circle(0.008, 2.0, push_depth_m);
  return [circle](double t) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * std::sin(0.5 * M_PI * t), Vec3::UnitZ()) *
                               Eigen::AngleAxisd(0.06 * std::sin(0.8 * M_PI * t), Vec3::UnitY()));
    return HandPose(circle(t), q);
  };
}

HandPose scripted_pose(double t) {
  static const PoseTrajectory explore = exploring_pose(0.04);
  return explore(t);
}

HandFeel soft_hand() { return HandFeel{}; }

HandFeel firm_hand() {
  HandFeel f;
  f.grip.stiffness_N_m = 1000.0;
  f.grip.damping_N_s_m = 8.0;
  f.wrist_Nm_rad = 5.0;
  f.wrist_Nm_s_rad = 0.03;
  return f;
}

HandFeel no_hand() {
  HandFeel f;
  f.holds = false;
  return f;
}

OperatorHand::OperatorHand(PoseTrajectory script) : script_(std::move(script)), mouse_(HandPose()) {}

void OperatorHand::set_target(const HandPose& pose) {
  mouse_.back() = pose;
  mouse_.publish();
}

HandPose OperatorHand::target(double t_s) {
  if (script_) return script_(t_s);
  mouse_.update();
  return mouse_.front();
}

Vec3 WristHand::torque_Nm(Nanos t, const Vec3& q, const Vec3& qd) {
  const Mat3 j = wrist_jacobian(q);
  const Vec3 omega = j * qd;  // frame F
  if (!holds_ && hand_.in_control()) {
    last_torque_Nm_.setZero();
    last_joint_torque_Nm_.setZero();
    return Vec3::Zero();
  }
  Vec3 torque_f = -damping_Nm_s_rad * omega;  // holds still while the Falcon homes
  if (hand_.in_control()) {
    const HandPose target = hand_.target(to_seconds(t - start_));
    // both orientations in frame F, where the wrist's rotation and Jacobian are
    const Mat3 f_target = wrist_rotation_for(params_, target.orientation.toRotationMatrix());
    const Mat3 f_now = wrist_rotation(q);
    torque_f += stiffness_Nm_rad * rotation_log(Eigen::Quaterniond(f_target * f_now.transpose()));
  }
  last_torque_Nm_ = mechanism_vector_to_device(torque_f);
  last_joint_torque_Nm_ = j.transpose() * torque_f;
  return last_joint_torque_Nm_;
}

}  // namespace falconry::devices
