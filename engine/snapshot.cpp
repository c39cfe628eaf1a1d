#include "engine/snapshot.hpp"

#include <algorithm>

namespace falconry::engine {

std::string fault_text(std::uint32_t f) {
  std::string s;
  if (f & kFaultNonFiniteWrench) s += " non-finite-wrench(latched: clear fault)";
  if (f & kFaultDisconnected) s += " disconnected";
  if (f & kFaultKinematics) s += " kinematics";
  if (f & kFaultLoopStall) s += " loop-stall";
  if (f & kFaultSaturated) s += " saturated";
  if (f & kFaultLimited) s += " at-limit";
  if (f & kFaultSlave) s += " slave-out-of-reach(holding)";
  if (f & kFaultLink) s += " link-down(no force; back when the other end answers)";
  if (f & kFaultDevice) s += " device-error(zero force while it lasts; a latched one waits for clear fault)";
  return s.empty() ? " none" : s;
}

double dissipated_energy_J(const HapticSnapshot& s) {
  return s.energy_J + s.energy_rotation_J - s.stored_energy_J;
}

bool energy_disturbed(const HapticSnapshot& s) {
  constexpr std::uint32_t kPartOfIt = kFaultLimited | kFaultSaturated;  // a buzz's own
  return (s.faults & ~kPartOfIt) != 0 || s.device_faults != 0 || s.ramp < 1.0;
}

namespace {

void add_vec3(std::vector<SnapshotField>& f, const std::string& prefix, const std::string& unit,
              Vec3 HapticSnapshot::*member) {
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    f.push_back({prefix + axis[i] + unit, [member, i](const HapticSnapshot& s) { return (s.*member)[i]; }});
  }
}

std::vector<SnapshotField> make_fields() {
  std::vector<SnapshotField> f;
  f.push_back({"t_s", [](const HapticSnapshot& s) { return s.t_s; }});
  f.push_back({"tick", [](const HapticSnapshot& s) { return double(s.tick); }});
  add_vec3(f, "tool_", "_m", &HapticSnapshot::tool_position_m);
  add_vec3(f, "tool_v", "_m_s", &HapticSnapshot::tool_velocity_m_s);
  for (int k = 0; k < 2; ++k) {
    const char* axis[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      f.push_back({"falcon" + std::to_string(k + 1) + "_" + axis[i] + "_m",
                   [k, i](const HapticSnapshot& s) { return s.falcon_position_m[k][i]; }});
    }
  }
  const char* q[4] = {"qw", "qx", "qy", "qz"};
  for (int i = 0; i < 4; ++i) f.push_back({q[i], [i](const HapticSnapshot& s) { return s.orientation_wxyz[i]; }});
  add_vec3(f, "f", "_N", &HapticSnapshot::force_N);
  add_vec3(f, "tau", "_Nm", &HapticSnapshot::torque_Nm);
  for (int i = 0; i < 9; ++i) {
    f.push_back({"joint" + std::to_string(i + 1) + "_Nm", [i](const HapticSnapshot& s) { return s.joint_torque_Nm[i]; }});
  }
  for (int i = 0; i < 6; ++i) {
    f.push_back({"cmd" + std::to_string(i + 1), [i](const HapticSnapshot& s) { return double(s.motor_commands[i]); }});
  }
  add_vec3(f, "hand_f", "_N", &HapticSnapshot::operator_force_N);
  add_vec3(f, "hand_tau", "_Nm", &HapticSnapshot::operator_torque_Nm);
  add_vec3(f, "hand_joint", "_Nm", &HapticSnapshot::operator_joint_torque_Nm);
  f.push_back({"energy_J", [](const HapticSnapshot& s) { return s.energy_J; }});
  f.push_back({"energy_rot_J", [](const HapticSnapshot& s) { return s.energy_rotation_J; }});
  f.push_back({"stored_energy_J", [](const HapticSnapshot& s) { return s.stored_energy_J; }});
  f.push_back({"pc_damping_N_s_m", [](const HapticSnapshot& s) { return s.controller_damping_N_s_m; }});
  f.push_back({"pc_damping_Nm_s_rad", [](const HapticSnapshot& s) { return s.controller_damping_Nm_s_rad; }});
  f.push_back({"buttons", [](const HapticSnapshot& s) { return double(s.buttons); }});
  f.push_back({"period_error_us", [](const HapticSnapshot& s) { return s.period_error_us; }});
  f.push_back({"compute_us", [](const HapticSnapshot& s) { return s.compute_us; }});
  f.push_back({"overruns", [](const HapticSnapshot& s) { return double(s.overruns); }});
  f.push_back({"faults", [](const HapticSnapshot& s) { return double(s.faults); }});
  f.push_back({"device_faults", [](const HapticSnapshot& s) { return double(s.device_faults); }});
  return f;
}

}  // namespace

const std::vector<SnapshotField>& snapshot_fields() {
  static const std::vector<SnapshotField> fields = make_fields();
  return fields;
}

bool select_fields(const std::vector<SnapshotField>& fields, const std::vector<std::string>& names,
                   std::vector<SnapshotField>& out, std::string& missing) {
  out.clear();
  for (const std::string& name : names) {
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const SnapshotField& f) { return f.name == name; });
    if (it == fields.end()) {
      missing = name;
      return false;
    }
    out.push_back(*it);
  }
  return true;
}

}  // namespace falconry::engine
