#include "devices/composite/dual_falcon_device.hpp"

namespace falconry::devices {

DualFalconDevice::DualFalconDevice(std::array<FalconDriver*, 2> drivers, const DualFalconGeometry& geometry,
                                   std::vector<std::uint8_t> firmware)
    : drivers_(drivers), geometry_(geometry), mapping_(drivers[0]->model(), geometry), firmware_(std::move(firmware)) {}

Status DualFalconDevice::start(Clock& clock, const StartProgress& progress) {
  Status s = start_falcon(*drivers_[0], firmware_, clock, "Falcon 1 of the stylus", progress);
  if (s) s = start_falcon(*drivers_[1], firmware_, clock, "Falcon 2 of the stylus", progress);
  return s;
}

void DualFalconDevice::clear_faults() {
  for (FalconDriver* d : drivers_) d->clear_faults();
}

void DualFalconDevice::stop() {
  for (FalconDriver* d : drivers_) d->deactivate();
}

DeviceStatus DualFalconDevice::read(Nanos now) {
  const DeviceStatus status = worst(drivers_[0]->read(now), drivers_[1]->read(now));
  const FalconState& a = drivers_[0]->state();
  const FalconState& b = drivers_[1]->state();
  sample_.valid = a.position_valid && b.position_valid;
  sample_.buttons = static_cast<std::uint8_t>(a.buttons | b.buttons);
  sample_.faults = a.faults | b.faults;
  parts_ok_ = status == DeviceStatus::ok;
  if (!sample_.valid) return status;
  // the drivers have solved their FKs: the mapping takes it from there
  mapping_.set_falcons({a.position_m, b.position_m}, {a.dx_dtheta, b.dx_dtheta});
  const StylusPose& pose = mapping_.pose();
  sample_.falcon_position_m = {a.position_m, b.position_m};
  sample_.position_m = pose.handle_m;
  const Vec3 va = geometry_.falcons[0].device_R_falcon * a.velocity_m_s;
  const Vec3 vb = geometry_.falcons[1].device_R_falcon * b.velocity_m_s;
  sample_.velocity_m_s = vb + geometry_.handle_ratio * (va - vb);
  sample_.orientation = pose.orientation;
  return status;
}

DeviceStatus DualFalconDevice::write(const Vec3& force_N, const Vec3& torque_Nm) {
  // an invalid pose renders nothing
  // one part in trouble (silent, faulted) and the whole device renders nothing
  const bool render = sample_.valid && parts_ok_;
  const Vec3 F = render ? force_N : Vec3::Zero();
  const Vec3 tau = render ? torque_Nm : Vec3::Zero();
  const DualMotorCommands& c = mapping_.render(F, tau);
  // one scale for both Falcons keeps the wrench's direction: the mapping has
  // computed each Falcon's commands, the drivers send them
  DeviceStatus status = DeviceStatus::ok;
  for (std::size_t i = 0; i < 2; ++i) {
    status = worst(status, drivers_[i]->write(c.falcons[i], c.torques_Nm[i], c.scale * mapping_.falcon_forces_N()[i]));
    copy_falcon_output(drivers_[i]->state(), output_, static_cast<int>(i));
  }
  sample_.faults = drivers_[0]->state().faults | drivers_[1]->state().faults;
  // nothing rendered is nothing cut (before the first pose the mapping has no
  // Jacobian, and its scale says nothing)
  output_.saturated = render && c.scale < 1.0;
  output_.force_N = c.scale * F;
  output_.torque_Nm = c.scale * (tau - mapping_.wrench().unrendered_roll_Nm * mapping_.pose().axis);
  return status;
}

}  // namespace falconry::devices
