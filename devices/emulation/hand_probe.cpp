#include "devices/emulation/hand_probe.hpp"

namespace falconry::devices {

HandReading EmulatedHands::reading(const DeviceSample& s) const {
  HandReading r;
  if (stylus_ && grips_.size() == 2) {
    // each grip pushes in its own Falcon's frame, at its joint on the stylus
    const StylusPose pose = stylus_pose(*stylus_, s.falcon_position_m[0], s.falcon_position_m[1]);
    const Wrench w = grip_forces_at_handle(*stylus_, pose, {grips_[0]->last_force_N(), grips_[1]->last_force_N()});
    r.force_N = w.force_N;
    r.torque_Nm = w.torque_Nm;
    return r;
  }
  if (!grips_.empty()) r.force_N = grips_[0]->last_force_N();
  if (wrist_) {
    r.torque_Nm = wrist_->last_torque_Nm();
    r.joint_torque_Nm = wrist_->last_joint_torque_Nm();
  }
  return r;
}

}  // namespace falconry::devices
