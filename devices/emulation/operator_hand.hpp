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
#include "devices/emulation/scripted_hand.hpp"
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

// A slow walk over the workspace: an 8 mm exploring circle at 2 s a lap
// (small enough to keep each Falcon of the stylus inside its spherical
// constraint: 25 mm pushed one out, at the torque limit), pushing along -x
// to `push_depth_m` once a lap, while the orientation nods 0.15 rad about y
// and swings 0.2 about z.
PoseTrajectory exploring_pose(double push_depth_m);
// the headless runs' hand: the walk, pushing 40 mm in (20 mm past the wall scene's wall)
HandPose scripted_pose(double t_s);

// How firmly the emulated operator holds the device: each Falcon grip's
// spring-damper and the wrist's rotational one.
//   soft: a relaxed grip (250 N/m, 4 N s/m; 1.5 N m/rad at the wrist): the
//         scripted players' and the headless runs' hand;
//   firm: a hand that holds its aim (1000 N/m, 8 N s/m; 5 N m/rad): the
//         mouse's, whose user sees the plate sag but cannot feel it and lean
//         in as a hand on the device does (chosen; measured: through the soft
//         wrist hand the ball's torque tipped the plate faster than a player
//         with a human's 200 ms reaction could catch it).
//   none: strokes the grip through homing, then lets go over half a second:
//         nothing holds the device (the Z-width demo's device alone).
struct HandFeel {
  HandParams grip;
  double wrist_Nm_rad = 1.5;
  double wrist_Nm_s_rad = 0.01;
  bool holds = true;  // false: no hand once homing is done
};
HandFeel soft_hand();
HandFeel firm_hand();
HandFeel no_hand();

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
  WristHand(OperatorHand& hand, const WristParams& params, Nanos start, const HandFeel& feel = soft_hand())
      : stiffness_Nm_rad(feel.wrist_Nm_rad), damping_Nm_s_rad(feel.wrist_Nm_s_rad), hand_(hand), params_(params),
        start_(start), holds_(feel.holds) {}
  Vec3 torque_Nm(Nanos t, const Vec3& q_rad, const Vec3& qd_rad_s) override;
  double stiffness_Nm_rad;
  double damping_Nm_s_rad;
  // the torque the hand last applied, device frame (what the seed's wrist force sensor reads)
  const Vec3& last_torque_Nm() const { return last_torque_Nm_; }
  const Vec3& last_joint_torque_Nm() const { return last_joint_torque_Nm_; }

 private:
  Vec3 last_torque_Nm_ = Vec3::Zero();
  Vec3 last_joint_torque_Nm_ = Vec3::Zero();
  OperatorHand& hand_;
  WristParams params_;
  Nanos start_;
  bool holds_;
};

}  // namespace falconry::devices
