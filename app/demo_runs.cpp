#include "app/demo_runs.hpp"

#include <sstream>

namespace falconry::app {

SessionOptions sweep_session(const Config& config, double seconds) {
  SessionOptions so;
  so.config = config;
  so.clock = "simulated";
  so.duration = from_seconds(seconds);
  so.keep_every = 1;
  so.write_csv = false;
  return so;
}

std::string SweepTally::said() const {
  const std::size_t n = sessions.load(), zero = at_zero.load();
  if (n == 0) return "no session started";
  if (zero == n) return "each of the " + std::to_string(n) + " sessions left its device at zero force";
  return std::to_string(n - zero) + " of the " + std::to_string(n) + " sessions did NOT leave the device at zero force";
}

const std::vector<engine::HapticSnapshot>* run_sweep_point(Session& session, const std::string& scene,
                                                            const std::string& device, const std::string& what,
                                                            SweepTally& tally, std::string& error) {
  if (!session.open(scene, device, error)) return nullptr;
  std::ostringstream report, problems;
  const int code = session.run_and_report(report, problems);
  ++tally.sessions;
  if (DeviceRig* rig = session.rig();
      rig && rig->device().output().force_N == Vec3::Zero() && rig->device().output().torque_Nm == Vec3::Zero())
    ++tally.at_zero;
  if (interrupted()) return nullptr;
  if (code != 0 || session.kept().empty()) {
    error = what + " failed: " + Session::reason(problems.str());
    return nullptr;
  }
  return &session.kept();
}

}  // namespace falconry::app
