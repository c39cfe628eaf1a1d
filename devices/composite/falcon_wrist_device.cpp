#include "devices/composite/falcon_wrist_device.hpp"

namespace falconry::devices {

FalconWristDevice::FalconWristDevice(FalconDriver& falcon, WristDriver& wrist, const WristParams& params,
                                     std::vector<std::uint8_t> firmware)
    : falcon_(falcon),
      wrist_(wrist),
      mapping_(falcon.model(), params),
      tool_home_m_(tool_home_device_m(params)),
      firmware_(std::move(firmware)) {}

Status FalconWristDevice::start(Clock& clock, const StartProgress& progress) {
  Status s = start_falcon(falcon_, firmware_, clock, "Falcon of the wrist device", progress);
  if (s && progress) progress("wrist controller: hello");
  if (s) s = wrist_.configure();
  if (s) s = wrist_.activate();
  return s;
}

void FalconWristDevice::stop() {
  falcon_.deactivate();
  wrist_.deactivate();
}

DeviceStatus FalconWristDevice::read(Nanos now) {
  const DeviceStatus status = worst(falcon_.read(now), wrist_.read(now));
  const FalconState& f = falcon_.state();
  const WristState& w = wrist_.state();
  // a pose only once both parts have reported: before the wrist's first state
  // its joints read zero, 0.9 rad from its home (a scene's level taken then
  // was tilted to its stop)
  sample_.valid = f.position_valid && w.connected() && w.joints_valid;
  sample_.buttons = f.buttons;
  sample_.faults = f.faults | w.device_faults;
  parts_ok_ = status == DeviceStatus::ok;
  if (!sample_.valid) return status;
  // the driver has solved the Falcon's FK: the mapping takes it from there
  mapping_.set_falcon(f.position_mech_m, f.dx_dtheta, w.q_rad);
  sample_.position_m = mapping_.tool_position_device_m() - tool_home_m_;
  sample_.velocity_m_s = f.velocity_m_s;
  sample_.falcon_position_m[0] = f.position_m;
  // identity at the wrist's home pose, as Force Dimension's devices report identity at rest
  sample_.orientation = Eigen::Quaterniond(mapping_.orientation());
  return status;
}

DeviceStatus FalconWristDevice::write(const Vec3& force_N, const Vec3& torque_Nm) {
  // an invalid pose renders nothing; frame F has the mechanism's axes
  // one part in trouble (silent, faulted) and the whole device renders nothing
  const bool render = sample_.valid && parts_ok_;
  const Vec3 F = render ? force_N : Vec3::Zero();
  const Vec3 tau = render ? torque_Nm : Vec3::Zero();
  mapping_.render(device_vector_to_mechanism(F), device_vector_to_mechanism(tau));
  const DeviceStatus status =
      worst(falcon_.write(mapping_.falcon_commands(), mapping_.falcon_torques_Nm(), mapping_.falcon_commands().scale * F),
            wrist_.write(mapping_.wrist_currents_A()));
  const Vec3& joint = mapping_.wrist_joint_torques_Nm();
  const FalconState& f = falcon_.state();
  const WristState& w = wrist_.state();
  copy_falcon_output(f, output_, 0);
  for (int i = 0; i < 3; ++i) output_.joint_torque_Nm[static_cast<std::size_t>(3 + i)] = w.torque_Nm[i];
  output_.force_N = f.force_N;
  // the wrist scales its three joints together, so the rendered torque is the asked one scaled
  const double asked = joint.norm();
  output_.torque_Nm = asked > 0 ? Vec3((w.torque_Nm.norm() / asked) * tau) : Vec3(Vec3::Zero());
  output_.saturated = f.commands.saturated || w.saturated;
  sample_.faults = f.faults | w.device_faults;
  return status;
}

}  // namespace falconry::devices
