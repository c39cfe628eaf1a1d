// A simulated Falcon mechanism for the emulator: three motor joints with
// inertia, friction and end stops, the grip's mass under gravity, motor torque
// in, an external force on the grip (the operator's hand) in.
#pragma once

#include <array>
#include <cstdint>

#include "core/clock.hpp"
#include "devices/falcon/falcon_kinematics.hpp"
#include "devices/falcon/falcon_model.hpp"

namespace falconry::devices {

// Anything that pushes on the grip (a scripted hand, a mouse-driven one).
class GripActor {
 public:
  virtual ~GripActor() = default;
  // force on the grip, mechanism frame, at time t for the grip's pose
  virtual Vec3 force_mech_N(Nanos t, const Vec3& position_mech_m, const Vec3& velocity_mech_m_s) = 0;
};

// Chosen values: not measured on a Falcon, but of its order (the arm and the
// rotor reflected through the 7.7:1 capstan; a 60 g grip), so the emulated
// device moves and resonates like a light desktop device.
struct MechanismParams {
  double joint_inertia_kg_m2 = 4.0e-4;
  double effector_mass_kg = 0.06;
  double viscous_Nm_s = 2.0e-3;          // per joint, N m per rad/s
  double coulomb_Nm = 2.0e-3;            // per joint
  double coulomb_smoothing_rad_s = 0.05; // tanh width of the dry friction
  double gravity_m_s2 = 9.81;            // along -y of the mechanism frame (y is up)
  // end stops at the arm travel of the model: a stiff spring and damper beyond it
  double stop_stiffness_Nm_rad = 20.0;
  double stop_damping_Nm_s = 0.05;
  Nanos substep{std::chrono::microseconds(250)};
};

class FalconMechanism {
 public:
  FalconMechanism(const FalconModel& model, const MechanismParams& params, const Vec3& start_mech_m);

  // Integrates from time t over dt with constant motor torques; the actor is
  // asked for its force every substep (it may be null).
  void advance(Nanos t, Nanos dt, const Vec3& motor_torque_Nm, GripActor* actor);

  const Vec3& theta_rad() const { return theta_; }
  const Vec3& omega_rad_s() const { return omega_; }
  const Vec3& position_mech_m() const { return position_; }
  Vec3 velocity_mech_m_s() const { return J_ * omega_; }
  const Vec3& last_actor_force_mech_N() const { return actor_force_; }
  std::uint64_t fk_failures() const { return fk_failures_; }

 private:
  void update_kinematics();

  const FalconModel& model_;
  MechanismParams params_;
  Vec3 theta_ = Vec3::Zero();
  Vec3 omega_ = Vec3::Zero();
  Vec3 position_ = Vec3::Zero();
  Mat3 J_ = Mat3::Identity();
  Vec3 actor_force_ = Vec3::Zero();
  FalconFkState fk_;
  std::uint64_t fk_failures_ = 0;
};

}  // namespace falconry::devices
