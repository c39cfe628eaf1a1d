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

const std::vector<engine::HapticSnapshot>* run_sweep_point(Session& session, const std::string& scene,
                                                            const std::string& device, const std::string& what,
                                                            std::string& error) {
  if (!session.open(scene, device, error)) return nullptr;
  std::ostringstream report, problems;
  const int code = session.run_and_report(report, problems);
  if (interrupted()) return nullptr;
  if (code != 0 || session.kept().empty()) {
    error = what + " failed: " + Session::reason(problems.str());
    return nullptr;
  }
  return &session.kept();
}

}  // namespace falconry::app
