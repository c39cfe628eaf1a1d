// The time-domain passivity observer of Hannaford and Ryu (2002) on one
// device port, and their passivity controller, which adds the damping the
// observer says is missing (off unless asked for).
//
// The port is the device's tool: the wrench the device rendered, and the
// tool's motion. What the observer counts is the work the hand did on the
// device since it started: each tick, the wrench sent the tick before (a
// zero-order hold keeps it on the motors until the next command) times the
// displacement since then,
//     E(n) = -sum_k  F(k-1) . (x(k) - x(k-1))  +  tau(k-1) . theta(k-1 -> k).
// E >= 0 at every n is passivity: the device never gave back more than it took
// (a spring's stored energy is in E until it returns). E < 0: the rendering
// has generated E of energy. With the held wrench against the displacement
// that follows it, a zero-order-held spring shows the energy it really adds
// (K/2 per squared step), which a backward-difference observer, F(k) against
// x(k) - x(k-1), would hide. Plain data and arithmetic: no allocation.
#pragma once

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"

namespace falconry::engine {

// what the observer has counted, joules
struct PortEnergy {
  double translation_J = 0.0;
  double rotation_J = 0.0;
  double total_J() const { return translation_J + rotation_J; }
};

// The energy through one port split by its direction (the time-domain
// passivity approach's bookkeeping, Ryu, Artigas and Preusche 2010): work
// done on the port adds to in_J, work the port did to out_J. Both only grow.
struct EnergyFlow {
  double in_J = 0.0;
  double out_J = 0.0;
  void add(double work_J) {
    if (work_J > 0.0) in_J += work_J;
    else out_J -= work_J;
  }
};

class PassivityObserver {
 public:
  // forgets the pose, the held wrench and the energy
  void reset() { *this = PassivityObserver(); }
  // counts from now on, as if the port had been passive up to here: the
  // count starts at what the task's springs hold (so the count less what they
  // hold starts at 0), the pose and the held wrench go on (a tuning session's
  // "from now"; the controller then pays back only what is generated after)
  void restart_count(double stored_J) { energy_ = PortEnergy{stored_J, 0.0}; }
  // the tool's pose read this tick, before its wrench is sent
  void observe(const Vec3& position_m, const Eigen::Quaterniond& orientation);
  // no pose this tick (a fault): the next pose starts a new count of motion
  // (the held wrench was zero while it lasted: the runtime sends none)
  void lose_pose() { has_pose_ = false; }
  // the wrench the device rendered this tick, held until the next
  void sent(const Vec3& force_N, const Vec3& torque_Nm) {
    held_force_N_ = force_N;
    held_torque_Nm_ = torque_Nm;
  }

  const PortEnergy& energy() const { return energy_; }
  // the tool's motion over the last tick (zero before two poses)
  const Vec3& step_m() const { return step_m_; }
  const Vec3& turn_rad() const { return turn_rad_; }

 private:
  PortEnergy energy_{};
  Vec3 last_position_m_ = Vec3::Zero();
  Eigen::Quaterniond last_orientation_ = Eigen::Quaterniond::Identity();
  Vec3 held_force_N_ = Vec3::Zero();
  Vec3 held_torque_Nm_ = Vec3::Zero();
  Vec3 step_m_ = Vec3::Zero();
  Vec3 turn_rad_ = Vec3::Zero();
  bool has_pose_ = false;
};

// Hannaford and Ryu's passivity controller: when the observed energy is
// negative, a damper on the port's motion that dissipates it within one tick,
// alpha = -E / (T |v|^2), capped (a tool almost at rest would otherwise ask for
// an unbounded damper; the force guard's limits still apply after it).
struct PassivityControl {
  Wrench wrench{};                  // add to the task's wrench, before the guard
  double damping_N_s_m = 0.0;       // alpha on translation, this tick
  double damping_Nm_s_rad = 0.0;    // and on rotation
};

// Chosen caps: the wall's damping slider's top and twice the coupling's
// rotational damper of seed 000's Table 1 (1.2 N m s/rad).
inline constexpr double kMaxControllerDamping_N_s_m = 40.0;
inline constexpr double kMaxControllerDamping_Nm_s_rad = 2.4;

// The controller's wrench for this tick, from what `observer` counted up to
// the pose it was given this tick and the tool's motion over the last period.
// `stored_J`, what the task's springs hold now (HapticTask::stored_energy_J,
// on the translation channel), is taken out of the count first: the deficit
// paid is what the rendering generated, not hidden behind what a spring holds
// (a wall held into at 12 kN/m holds millijoules, and a buzz would go on
// until it had spent them all). Chosen over Hannaford and Ryu's count alone.
PassivityControl passivity_control(const PassivityObserver& observer, double period_s, double stored_J = 0.0);

// The damper alpha that takes `deficit_J` out over one period of `period_s`
// while the port moves `step` a period: alpha |step|^2 / T = deficit, capped
// at `cap` (0 with no deficit or no motion).
double passivity_damper(double deficit_J, const Vec3& step, double period_s, double cap);

// How much generated energy is worth a word (the panel's and the guided
// demo's): a stable contact's impact on a damped wall makes a few millijoules
// (the hand absorbs them); a buzz makes tens within seconds.
inline constexpr double kGeneratingSome_J = 1e-3;
inline constexpr double kGeneratingMuch_J = 10e-3;

}  // namespace falconry::engine
