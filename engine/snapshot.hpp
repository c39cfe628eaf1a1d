// What the haptic thread publishes each tick: the device's pose, the wrench it
// rendered, joint torques, loop figures and faults. Plain data, trivially
// copyable, so it crosses threads through the lock-free exchanges whole.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/eigen_types.hpp"

namespace falconry::engine {

// fault bits of a snapshot
inline constexpr std::uint32_t kFaultNonFiniteWrench = 1u << 0;
inline constexpr std::uint32_t kFaultDisconnected = 1u << 1;
inline constexpr std::uint32_t kFaultKinematics = 1u << 2;
// the tick came more than 5 ms (ForceLimits::stall) after the last: the force ramps in again
inline constexpr std::uint32_t kFaultLoopStall = 1u << 3;
// a motor command beyond the device's range, scaled down to it
inline constexpr std::uint32_t kFaultSaturated = 1u << 4;
// the scene's own: a slave arm asked for a pose it cannot reach (and holding)
inline constexpr std::uint32_t kFaultSlave = 1u << 5;
// the device said error: a transfer failed, or it reports a latched fault of
// its own (the wrist's watchdog or overcurrent); output is zero while it lasts
inline constexpr std::uint32_t kFaultDevice = 1u << 6;
// the wrench was cut to the force or torque limit ([safety] max_force_N, max_torque_Nm)
inline constexpr std::uint32_t kFaultLimited = 1u << 7;
// a teleoperation link's other end has been silent past its deadline: no
// force (the master), the pose held (the slave), until samples return
inline constexpr std::uint32_t kFaultLink = 1u << 8;

// the names of the bits set in `faults`, each after a space (with what to do
// where the fault holds until cleared), or " none"
std::string fault_text(std::uint32_t faults);

// What a snapshot's port has dissipated so far: the observer's count less
// what the task's springs still hold. It never falls while the rendering is
// passive; where it falls, the rendering generated the difference. (A spring
// giving back what it stored lowers the observer's count alone: that is no
// generation.)
struct HapticSnapshot;
double dissipated_energy_J(const HapticSnapshot& s);
// A fault other than the force at its limit, or the force ramping in after
// one (or at the start): the guard's ramp at depth makes energy no gain made
// (a loaded machine stalls the loop), so a tuning judgement leaves it out.
bool energy_disturbed(const HapticSnapshot& s);

// the scene's live gains, as the haptic thread uses them
inline constexpr std::size_t kSnapshotParams = 20;
// room for the scene's view (its own trivially copyable struct)
inline constexpr std::size_t kSceneViewBytes = 1024;

// a body's pose in a scene's view, for the frame
struct SnapshotBody {
  float position[3] = {0, 0, 0};
  float orientation_wxyz[4] = {1, 0, 0, 0};
};

// One end of a teleoperation link, as of its tick (engine/teleop_channel.hpp):
// the link's figures and the passivity layer's energies, translation
struct LinkFigures {
  bool active = false;  // this task is an end of a link
  bool slave = false;   // which end
  bool up = false;      // samples arriving within the deadline
  std::uint8_t channel = 0;  // engine::ChannelKind
  double delay_s = -1.0;     // half the round trip (-1: none measured yet)
  double jitter_s = 0.0;     // RFC 3550's
  double age_s = -1.0;       // of the newest sample (-1: none yet)
  std::uint64_t received = 0, lost = 0, reordered = 0, drops = 0;
  std::uint64_t foreign = 0;   // packets from a second end on the same topics, ignored
  std::uint64_t not_followed = 0;  // master: packets from a slave that follows another master, not used
  std::uint64_t peer_session = 0;  // the other end's session followed (0: none yet)
  std::uint64_t sessions = 0;  // runs of the other end seen (a restart is another)
  double energy_in_J = 0.0, energy_out_J = 0.0;  // through this end's port
  double remote_in_J = 0.0;                      // what the other end says entered there
  double held_back_N = 0.0;                      // the force the master's TDPA took away this tick
  double drift_m = 0.0;                          // the slave's command behind the master's pose
  double share = 0.0;                            // the master's force ramp after the link returns
  std::array<double, 3> remote_force_N{};        // the slave's wrench as it arrived (master units)
  std::array<double, 3> slave_force_now_N{};     // in one process: what the slave returns this tick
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
  // the passivity observer on the tool's port (passivity_observer.hpp): the
  // work the hand did on the device since the start, in translation and in
  // rotation (< 0: the device has generated energy)
  double energy_J = 0.0;
  double energy_rotation_J = 0.0;
  double stored_energy_J = 0.0;  // what the task's springs hold now (HapticTask::stored_energy_J)
  // the passivity controller's damper this tick (0 when off or not needed)
  double controller_damping_N_s_m = 0.0;
  double controller_damping_Nm_s_rad = 0.0;
  bool controller_on = false;
  // the world
  Vec3 operator_force_N = Vec3::Zero();  // an emulated operator's hand, for the record
  Vec3 operator_torque_Nm = Vec3::Zero();  // and its torque, where the hand can twist
  Vec3 operator_joint_torque_Nm = Vec3::Zero();  // that torque on the wrist's joints 4-6 (the seed's sensor)
  // the scene's view: what its frame and its record need, typed by the scene
  // (write_view / read_view below)
  alignas(8) std::array<std::byte, kSceneViewBytes> scene_view{};
  std::array<double, kSnapshotParams> params{};
  std::uint64_t params_applied = 0;  // parameter sets taken so far
  double ramp = 0.0;                 // the force ramp's factor, 0..1
  // loop
  double period_error_us = 0.0;
  double compute_us = 0.0;
  std::uint64_t overruns = 0;
  std::uint32_t faults = 0;  // kFault* bits, as of this tick
  std::uint32_t fault_count = 0;  // how many times one came up (a limit reached is not one)
  std::uint32_t faults_seen = 0;  // every kFault* bit that has come up since the start, limits left out
  // the device's own (devices::kDeviceFault* bits), how many times one came up, and which have
  std::uint32_t device_faults = 0;
  std::uint32_t device_fault_count = 0;
  std::uint32_t device_faults_seen = 0;
  LinkFigures link{};  // when the task is an end of a teleoperation link
};

// A scene's view into and out of a snapshot: any trivially copyable struct
// that fits, copied whole.
template <class View>
void write_view(HapticSnapshot& s, const View& view) {
  static_assert(std::is_trivially_copyable_v<View> && sizeof(View) <= kSceneViewBytes);
  std::memcpy(s.scene_view.data(), &view, sizeof(View));
}
template <class View>
View read_view(const HapticSnapshot& s) {
  static_assert(std::is_trivially_copyable_v<View> && sizeof(View) <= kSceneViewBytes);
  View view;
  std::memcpy(&view, s.scene_view.data(), sizeof(View));
  return view;
}

// One member of a scene's view, read without copying the rest (for its CSV column).
template <class View, class T>
T read_view_member(const HapticSnapshot& s, T View::*member) {
  static_assert(std::is_trivially_copyable_v<View> && std::is_standard_layout_v<View>);
  static const View probe{};
  const auto at = static_cast<std::size_t>(reinterpret_cast<const std::byte*>(&(probe.*member)) -
                                           reinterpret_cast<const std::byte*>(&probe));
  T value;
  std::memcpy(&value, s.scene_view.data() + at, sizeof(T));
  return value;
}

// One CSV column: its name and how to read it from a snapshot.
struct SnapshotField {
  SnapshotField(std::string column, std::function<double(const HapticSnapshot&)> read)
      : name(std::move(column)), get(std::move(read)) {}
  std::string name;
  std::function<double(const HapticSnapshot&)> get;
};

// Every field of the snapshot itself, by CSV column name (t_s, tool_x_m,
// fx_N, joint1_Nm, ...); a scene adds its parameters' and its view's.
const std::vector<SnapshotField>& snapshot_fields();
// the named ones of `fields`, in the order asked; false and `missing` for a name not there
bool select_fields(const std::vector<SnapshotField>& fields, const std::vector<std::string>& names,
                   std::vector<SnapshotField>& out, std::string& missing);

}  // namespace falconry::engine
