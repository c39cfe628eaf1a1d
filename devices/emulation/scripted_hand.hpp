// A simulated operator hand: a spring-damper that pulls the grip toward a
// scripted trajectory, so emulated runs close the loop the way a person does.
#pragma once

#include <functional>

#include "devices/emulation/falcon_mechanism.hpp"
#include "devices/falcon/falcon_model.hpp"

namespace falconry::devices {

struct HandParams {
  double stiffness_N_m = 250.0;  // a relaxed grip (chosen; a firm one, firm_hand(), is 1000)
  double damping_N_s_m = 4.0;
  double max_force_N = 20.0;
};

// device-frame target position at a time in seconds since the hand started
using HandTrajectory = std::function<Vec3(double t_s)>;

class ScriptedHand final : public GripActor {
 public:
  ScriptedHand(const FalconModel& model, HandTrajectory trajectory, Nanos start, HandParams params = {});

  Vec3 force_mech_N(Nanos t, const Vec3& position_mech_m, const Vec3& velocity_mech_m_s) override;

  // the force the hand last applied, device frame (what a force sensor in the grip would read)
  const Vec3& last_force_N() const { return last_force_N_; }
  Vec3 target_m(Nanos t) const;
  // how firmly it holds at `t_s` since it started, 0..1 (default: always 1);
  // a hand that lets go after homing scales its spring and damper down to none
  void set_grip_strength(std::function<double(double t_s)> strength) { strength_ = std::move(strength); }

 private:
  const FalconModel& model_;
  HandTrajectory trajectory_;
  Nanos start_;
  HandParams params_;
  std::function<double(double)> strength_;
  Vec3 last_force_N_ = Vec3::Zero();
};

// The homing stroke (pull the grip out toward the user, push it in, back to
// the centre) over `duration_s`, then `after`, its clock starting at zero.
HandTrajectory homing_stroke_then(HandTrajectory after, double duration_s = 2.0);

// A slow horizontal circle of `radius_m` at `period_s`, dipping along -x (away
// from the user) by `push_depth_m` once a period: exercises all three axes.
HandTrajectory exploring_circle(double radius_m = 0.025, double period_s = 2.0, double push_depth_m = 0.04);

}  // namespace falconry::devices
