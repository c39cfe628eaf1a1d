// Falcon kinematics: closed-form inverse kinematics per arm, forward
// kinematics by warm-started Newton iteration, the analytic Jacobian, and the
// force -> torque -> motor command map. Pure functions on the mechanism frame;
// nothing here allocates.
#pragma once

#include <array>
#include <cstdint>

#include "core/eigen_types.hpp"
#include "devices/falcon/falcon_model.hpp"

namespace falconry::devices {

// One arm's joint angles in Stamper's notation: theta1 is the motor (upper arm)
// angle, theta2 and theta3 the passive angles of the parallelogram.
struct ArmAngles {
  double theta1 = 0.0;
  double theta2 = 0.0;
  double theta3 = 0.0;
};

enum class IkStatus : std::uint8_t {
  ok,
  out_of_reach,  // some arm cannot reach the point (no real solution)
  singular,      // reachable, but an arm is at a singular configuration
};

const char* to_string(IkStatus status);

struct FalconIk {
  Vec3 theta_rad = Vec3::Zero();     // motor angle of each arm
  std::array<ArmAngles, 3> arms{};   // all angles per arm
  Mat3 dtheta_dx = Mat3::Zero();     // inverse Jacobian: row i = d(theta_i)/d(x)
};

// Inverse kinematics for the three arms at a mechanism-frame point.
// On anything but ok, `out` is left in an unspecified state.
IkStatus inverse_kinematics(const FalconModel& model, const Vec3& position_m, FalconIk& out);

// The forward Jacobian J = dx/dtheta from a solved IK (the inverse of
// dtheta_dx, in closed form). Returns false when it is singular.
bool forward_jacobian(const FalconIk& ik, Mat3& dx_dtheta);

enum class FkStatus : std::uint8_t {
  converged,
  not_converged,  // iterations ran out above the tolerance
  no_solution,    // the angles are not those of any reachable point
};

const char* to_string(FkStatus status);

// Warm-start memory for forward kinematics, owned by the caller (one per device).
struct FalconFkState {
  Vec3 position_m = Vec3::Zero();  // the last solution
  Vec3 previous_m = Vec3::Zero();  // the one before it
  bool warm = false;        // false: the next solve starts from the workspace centre
  bool has_previous = false;  // two solutions in a row: the next starts from their extrapolation
};

// Newton's error after a step s is at most kFkQuadraticBound_per_m |s|^2:
// measured over the workspace within the arms' travel (the worst ratio of the
// error after a step to the step's square is 51 per metre for starts up to
// 1 mm off), with a margin of four. falcon_kinematics_test checks it holds.
inline constexpr double kFkQuadraticBound_per_m = 200.0;

struct FkOptions {
  // the solution is within this of the true position: a step this short, or
  // one whose quadratic bound is (then the next evaluation, at the solution,
  // gives its Jacobian)
  double tolerance_m = 1e-9;
  int max_iterations = 30;
};

struct FkResult {
  FkStatus status = FkStatus::no_solution;
  Vec3 position_m = Vec3::Zero();  // valid only when converged
  Mat3 dx_dtheta = Mat3::Zero();   // forward Jacobian at the solution, when converged
  int iterations = 0;  // evaluations of the inverse kinematics (and its Jacobian), every attempt
  double last_step_m = 0.0;
};

// Solves theta(x) = theta_rad for x by Newton's method, starting from the
// position extrapolated from the last two solutions (from the last one when
// there is one, else from the workspace centre). It stops when Newton's
// quadratic convergence bounds the error below the tolerance, and returns the
// Jacobian evaluated at the solution: on a warm 1 kHz path at 0.2 m/s that is
// two evaluations of the inverse kinematics. On convergence state holds the
// new solution; on failure state is marked cold, so a stale position is never
// reused silently.
FkResult forward_kinematics(const FalconModel& model, const Vec3& theta_rad, FalconFkState& state,
                            const FkOptions& options = FkOptions{});

// tau = J^T F, with J = dx/dtheta (virtual work: tau . dtheta = F . dx).
inline Vec3 joint_torques_Nm(const Mat3& dx_dtheta, const Vec3& force_mech_N) {
  return dx_dtheta.transpose() * force_mech_N;
}

// Motor command counts per newton-metre of arm torque, with the sign Novint's
// driver uses (libnifalcon, empirical); the firmware takes +-4095.
inline constexpr double kCountsPerNm = -10000.0;
inline constexpr int kMaxMotorCommand = 4095;

struct MotorCommands {
  std::array<std::int16_t, 3> counts{};
  double scale = 1.0;      // < 1 when one joint saturated and all were scaled
  bool saturated = false;
};

// command = -10000 tau, limited to +-4095; when any joint would exceed the
// limit, all three are scaled by the same factor so the force keeps its
// direction.
MotorCommands motor_commands(const Vec3& torques_Nm);

// The torque a motor command asks for (inverse of motor_commands without saturation).
inline double torque_from_command_Nm(int counts) { return static_cast<double>(counts) / kCountsPerNm; }

}  // namespace falconry::devices
