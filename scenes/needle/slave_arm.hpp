// The slave of seed 000's teleoperation: a six-axis arm with a spherical
// wrist, PUMA-type, holding the needle. Its inverse kinematics is closed form
// by kinematic decoupling: the wrist centre fixes the first three joints (an
// arm angle, a shoulder and an elbow in the arm's vertical plane), the
// orientation the wrist's three (roll about the forearm, bend, roll about the
// tool).
//
// Proportions from a public PUMA 260 handout (inches): a 13.0 base height,
// 8.0 upper arm, 8.0 forearm to the wrist centre, 2.5 wrist centre to flange,
// and a 2.5 shoulder offset (read here as lateral, along the shoulder axis).
// The joint angle conventions are Falconry's (all zero: arm along +x,
// horizontal, tool along the forearm), so the limits below are chosen, of the
// PUMA's travel, not its numbers.
//
// Frames: z up, base on the table. The tool frame's x axis is the approach
// (the needle's direction), its origin the needle's tip.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"

namespace falconry::scenes {

using Joints6 = std::array<double, 6>;

struct SlaveArmGeometry {
  double base_height_m = 0.3302;     // 13.0 in
  double shoulder_offset_m = 0.0635;  // 2.5 in
  double upper_arm_m = 0.2032;       // 8.0 in
  double forearm_m = 0.2032;         // 8.0 in, elbow to wrist centre
  double wrist_to_flange_m = 0.0635;  // 2.5 in
  double tool_m = 0.10;              // flange to needle tip (chosen: a 10 cm needle)
  Joints6 min_rad{-2.8, -0.8, -2.6, -3.1, -2.2, -3.1};
  Joints6 max_rad{2.8, 3.9, 2.6, 3.1, 2.2, 3.1};
};

struct ArmPose {
  ArmPose() : position_m(Vec3::Zero()), orientation(Eigen::Quaterniond::Identity()) {}
  ArmPose(const Vec3& p, const Eigen::Quaterniond& q) : position_m(p), orientation(q) {}
  Vec3 position_m;                 // the tool tip
  Eigen::Quaterniond orientation;  // the tool frame; its x is the approach
};

// the arm's joints in space, for drawing it: the shoulder (turned by joint
// 1), the elbow (the upper arm's frame, x along it), the wrist centre (the
// forearm's frame) and the flange (the tool's frame)
struct ArmLinks {
  ArmPose shoulder, elbow, wrist, flange;
};
ArmLinks slave_links(const SlaveArmGeometry& g, const Joints6& q);

// the tool pose for the joints
ArmPose slave_forward(const SlaveArmGeometry& g, const Joints6& q);
// the wrist centre for the joints (the first three only)
Vec3 slave_wrist_centre(const SlaveArmGeometry& g, const Joints6& q);

// Every solution within the joint limits, nearest to `current` first (in the
// largest joint change); nothing when the pose is out of reach or every
// solution breaks a limit. Near the wrist's singularity (bend 0) the two
// rolls are split evenly.
std::optional<Joints6> slave_inverse(const SlaveArmGeometry& g, const ArmPose& target, const Joints6& current);

}  // namespace falconry::scenes
