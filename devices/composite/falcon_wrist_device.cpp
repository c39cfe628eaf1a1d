#include "devices/composite/falcon_wrist_device.hpp"

namespace falconry::devices {

FalconWristDevice::FalconWristDevice(FalconDriver& falcon, WristDriver& wrist, const WristParams& params,
                                     std::vector<std::uint8_t> firmware)
    : falcon_(falcon), wrist_(wrist), params_(params), firmware_(std::move(firmware)) {}

Status FalconWristDevice::start(Clock& clock) {
  Status s = start_falcon(falcon_, firmware_, clock, "Falcon of the wrist device");
  if (s) s = wrist_.configure();
  if (s) s = wrist_.activate();
  return s;
}

void FalconWristDevice::stop() {
  falcon_.deactivate();
  wrist_.deactivate();
}

void FalconWristDevice::read(Nanos now) {
  falcon_.read(now);
  wrist_.read(now);
  const FalconState& f = falcon_.state();
  const WristState& w = wrist_.state();
  sample_.valid = f.position_valid && w.connected();
  sample_.buttons = f.buttons;
  if (!sample_.valid) return;
  // the wrist centre sits of_z along the mechanism's z, which is the device's x
  sample_.position_m = f.position_m + mechanism_vector_to_device(Vec3(0, 0, params_.offset_z_m));
  sample_.velocity_m_s = f.velocity_m_s;
  sample_.falcon_position_m[0] = f.position_m;
  // frame F has the mechanism's axes; identity at the wrist's home pose, as
  // Force Dimension's devices report identity at rest
  sample_.orientation = Eigen::Quaterniond(wrist_orientation(params_, w.q_rad));
  jacobian_w_ = wrist_jacobian(w.q_rad);
}

void FalconWristDevice::write(const Vec3& force_N, const Vec3& torque_Nm) {
  // eq. (11): force through the Falcon, torque through the wrist
  falcon_.write(force_N);
  const Vec3 joint = sample_.valid ? Vec3(jacobian_w_.transpose() * device_vector_to_mechanism(torque_Nm))
                                   : Vec3::Zero();
  wrist_.write(joint);
  const FalconState& f = falcon_.state();
  const WristState& w = wrist_.state();
  copy_falcon_output(f, output_, 0);
  for (int i = 0; i < 3; ++i) output_.joint_torque_Nm[static_cast<std::size_t>(3 + i)] = w.torque_Nm[i];
  output_.force_N = f.force_N;
  // the wrist scales its three joints together, so the rendered torque is the asked one scaled
  const double asked = joint.norm();
  output_.torque_Nm = asked > 0 ? Vec3((w.torque_Nm.norm() / asked) * torque_Nm) : Vec3(Vec3::Zero());
  output_.saturated = f.commands.saturated || w.saturated;
}

}  // namespace falconry::devices
