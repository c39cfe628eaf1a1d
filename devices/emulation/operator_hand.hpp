// The operator of an emulated device: during homing, strokes that sweep every
// axis through its index; after, a hand that follows a target pose, set by the
// mouse in the desktop app or by a script in headless runs. The hand is a
// spring-damper on each Falcon grip (and on the wrist's joints), so it pushes
// into a wall the way a relaxed hand does and the scene's force stops it.
#pragma once

#include <atomic>
#include <functional>

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"
#include "devices/composite/falcon_wrist.hpp"
#include "devices/wrist/wrist_emulator.hpp"
#include "core/exchange.hpp"

namespace falconry::devices {

// the pose of the device's tool, composite device frame
struct HandPose {
  HandPose() : position_m(Vec3::Zero()), orientation(Eigen::Quaterniond::Identity()) {}
  HandPose(const Vec3& p, const Eigen::Quaterniond& q) : position_m(p), orientation(q) {}
  Vec3 position_m;
  Eigen::Quaterniond orientation;
};

using PoseTrajectory = std::function<HandPose(double t_s)>;

// A slow walk over the workspace for headless runs: the exploring circle,
// pushing along -x (into the wall scene's wall) once a period, while the
// orientation nods about y and swings about z.
HandPose scripted_pose(double t_s);

class OperatorHand {
 public:
  // `script` empty: the hand follows set_target() (the mouse)
  explicit OperatorHand(PoseTrajectory script = {});

  // UI thread
  void set_target(const HandPose& pose);
  // homing is done: from strokes to the target
  void take_over() { in_control_.store(true, std::memory_order_release); }
  bool in_control() const { return in_control_.load(std::memory_order_acquire); }
  bool scripted() const { return static_cast<bool>(script_); }

  // haptic thread (the emulators call their actors from the device read):
  // where the tool should be at `t_s` since the hand started
  HandPose target(double t_s);

 private:
  PoseTrajectory script_;
  TripleBuffer<HandPose> mouse_;
  std::atomic<bool> in_control_{false};
};

// The hand on an emulated wrist: a rotational spring-damper toward the target
// orientation, through the wrist's Jacobian to joint torques.
class WristHand final : public JointActor {
 public:
  WristHand(OperatorHand& hand, const WristParams& params, Nanos start)
      : hand_(hand), params_(params), start_(start) {}
  Vec3 torque_Nm(Nanos t, const Vec3& q_rad, const Vec3& qd_rad_s) override;
  // a firm grip on a pen-sized handle (chosen; a human wrist holds a few N m/rad)
  double stiffness_Nm_rad = 1.5;
  double damping_Nm_s_rad = 0.01;
  // the torque the hand last applied, device frame (what the seed's wrist force sensor reads)
  const Vec3& last_torque_Nm() const { return last_torque_Nm_; }
  const Vec3& last_joint_torque_Nm() const { return last_joint_torque_Nm_; }

 private:
  Vec3 last_torque_Nm_ = Vec3::Zero();
  Vec3 last_joint_torque_Nm_ = Vec3::Zero();
  OperatorHand& hand_;
  WristParams params_;
  Nanos start_;
};

}  // namespace falconry::devices
