// The 5-DOF device of seed 000: two Falcons whose grips carry extensions
// ending in spherical joints A and B, joined by a rigid stylus. Position of the
// handle and the stylus direction (two angles) are sensed; force and the
// torque perpendicular to the stylus are rendered; roll about the stylus is
// neither. Everything here is in device frames: each Falcon's own (origin at
// its workspace centre) and the composite device's.
#pragma once

#include <array>

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"
#include "devices/falcon/falcon_kinematics.hpp"

namespace falconry::devices {

// Where one Falcon sits in the composite device frame.
struct FalconMount {
  Mat3 device_R_falcon = Mat3::Identity();  // the Falcon's device axes in the composite frame
  Vec3 centre_m = Vec3::Zero();             // the Falcon's workspace centre, composite frame
  Vec3 extension_m = Vec3::Zero();          // grip -> spherical joint, the Falcon's device frame
};

struct DualFalconGeometry {
  std::array<FalconMount, 2> falcons{};  // [0] carries joint A, [1] joint B
  double handle_ratio = 0.5;             // lambda: h = b + lambda (a - b)
  double rigid_length_m = 0.1652;        // |a - b| of the built stylus
};

// The default geometry, reproducing seed 000 (assets/devices/dual_falcon.toml
// says the same and which numbers are the paper's).
DualFalconGeometry seed_dual_falcon_geometry();

struct StylusPose {
  Vec3 joint_a_m = Vec3::Zero();
  Vec3 joint_b_m = Vec3::Zero();
  Vec3 handle_m = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // (a - b) / |a - b|
  // Roll convention: zero roll by construction. The orientation is the
  // shortest-arc rotation taking the home axis (the stylus direction with both
  // grips at their workspace centres) onto the measured axis.
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double link_length_m = 0.0;
  double length_drift_m = 0.0;  // measured minus rigid length: a health figure
};

// The joint point of one Falcon for its grip position (its device frame).
Vec3 joint_point_m(const FalconMount& mount, const Vec3& falcon_p_m);

// The home axis: the stylus direction with both grips at their centres.
Vec3 home_axis(const DualFalconGeometry& geometry);

StylusPose stylus_pose(const DualFalconGeometry& geometry, const Vec3& falcon1_p_m, const Vec3& falcon2_p_m);

// The inverse for the rigid stylus: each Falcon's grip (its device frame) that
// puts the handle at `handle_m` with the stylus turned by `orientation` from
// its home axis (roll about the stylus changes nothing).
std::array<Vec3, 2> grips_for_pose(const DualFalconGeometry& geometry, const Vec3& handle_m,
                                   const Eigen::Quaterniond& orientation);

struct StylusWrench {
  std::array<Vec3, 2> joint_forces_N{};   // at A and B, composite frame
  std::array<Vec3, 2> falcon_forces_N{};  // the same, each in its Falcon's device frame
  double unrendered_roll_Nm = 0.0;        // the part of the torque along the stylus
};

// Force balance F_a + F_b = F and (a - h) x F_a + (b - h) x F_b = tau - (tau.u)u,
// with the minimum-norm solution (no squeeze along the stylus). Composite frame,
// force and torque at the handle.
StylusWrench distribute_wrench(const DualFalconGeometry& geometry, const StylusPose& pose, const Vec3& force_N,
                               const Vec3& torque_Nm);

// What forces on the two grips (each in its Falcon's device frame, as a hand
// or a sensor in each grip measures them) add up to at the handle: the force
// and the torque about h, composite frame. The inverse of distribute_wrench
// for the perpendicular torque and the force.
Wrench grip_forces_at_handle(const DualFalconGeometry& geometry, const StylusPose& pose,
                             const std::array<Vec3, 2>& falcon_forces_N);

struct DualMotorCommands {
  std::array<MotorCommands, 2> falcons{};
  std::array<Vec3, 2> torques_Nm{};  // per Falcon, after the common scale
  double scale = 1.0;                // < 1 when either Falcon saturated: the whole wrench was scaled
};

// Each Falcon's force (its device frame) through its own J^T to motor
// commands; when either saturates, both are scaled by the same factor, so the
// rendered wrench keeps its direction.
DualMotorCommands dual_motor_commands(const std::array<Mat3, 2>& dx_dtheta, const std::array<Vec3, 2>& falcon_forces_N);

}  // namespace falconry::devices
