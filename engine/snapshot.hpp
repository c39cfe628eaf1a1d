// What the haptic thread publishes each tick: the device's pose, the wrench it
// rendered, joint torques, loop figures and faults. Plain data, trivially
// copyable, so it crosses threads through the lock-free exchanges whole.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/eigen_types.hpp"

namespace falconry::engine {

// fault bits of a snapshot
inline constexpr std::uint32_t kFaultNonFiniteWrench = 1u << 0;
inline constexpr std::uint32_t kFaultDisconnected = 1u << 1;
inline constexpr std::uint32_t kFaultKinematics = 1u << 2;
inline constexpr std::uint32_t kFaultLoopStall = 1u << 3;
inline constexpr std::uint32_t kFaultSaturated = 1u << 4;
// the scene's own: a slave arm asked for a pose it cannot reach (and holding)
inline constexpr std::uint32_t kFaultSlave = 1u << 5;
// the device said error: a transfer failed, or it reports a latched fault of
// its own (the wrist's watchdog or overcurrent); output is zero while it lasts
inline constexpr std::uint32_t kFaultDevice = 1u << 6;

// the scene's live gains, as the haptic thread uses them
inline constexpr std::size_t kSnapshotParams = 16;
// bodies of the scene (a ball, a plate, a needle) for the frame
inline constexpr std::size_t kSnapshotBodies = 8;

struct SnapshotBody {
  float position[3] = {0, 0, 0};
  float orientation_wxyz[4] = {1, 0, 0, 0};
};

struct HapticSnapshot {
  double t_s = 0.0;
  std::uint64_t tick = 0;
  // device
  std::array<Vec3, 2> falcon_position_m{Vec3::Zero(), Vec3::Zero()};  // each Falcon in its own device frame
  Vec3 tool_position_m = Vec3::Zero();      // the device's tool point, its device frame
  Vec3 tool_velocity_m_s = Vec3::Zero();
  std::array<double, 4> orientation_wxyz{1, 0, 0, 0};
  std::uint8_t buttons = 0;
  // output
  Vec3 force_N = Vec3::Zero();  // rendered, after safety
  Vec3 torque_Nm = Vec3::Zero();
  std::array<double, 9> joint_torque_Nm{};  // Falcon 1, then Falcon 2 or the wrist, then the wrist
  std::array<std::int16_t, 6> motor_commands{};
  // the world
  Vec3 operator_force_N = Vec3::Zero();  // an emulated operator's hand, for the record
  double scene_value = 0.0;              // the scene's own figure (penetration, depth, ...)
  Vec3 operator_torque_Nm = Vec3::Zero();  // and its torque, where the hand can twist
  Vec3 operator_joint_torque_Nm = Vec3::Zero();  // that torque on the wrist's joints 4-6 (the seed's sensor)
  std::array<SnapshotBody, kSnapshotBodies> bodies{};
  std::array<double, 12> figures{};  // the scene's other figures (its header says which)
  std::array<double, kSnapshotParams> params{};
  std::uint64_t params_applied = 0;  // parameter sets taken so far
  double ramp = 0.0;                 // the force ramp's factor, 0..1
  // loop
  double period_error_us = 0.0;
  double compute_us = 0.0;
  std::uint64_t overruns = 0;
  std::uint32_t faults = 0;  // kFault* bits, as of this tick
  std::uint32_t fault_count = 0;
};

struct SnapshotField {
  std::string name;
  std::function<double(const HapticSnapshot&)> get;
};

// Every recordable field, by CSV column name (t_s, tool_x_m, fx_N, tau1_Nm, ...).
const std::vector<SnapshotField>& snapshot_fields();

}  // namespace falconry::engine
