#include "app/config.hpp"

#include <cmath>

#include "app/toml_reader.hpp"

namespace falconry::app {

Status load_config(const std::filesystem::path& path, Config& config) {
  TomlReader r(path);
  // read into a copy: a file that fails half-way changes nothing
  Config next = config;
  std::string firmware, out;
  double ramp_s = to_seconds(next.limits.ramp);
  double cpu = next.haptic_cpu;
  const bool ok =
      r.string("falcon.firmware", firmware) && r.string("falcon.serial", next.serial) &&
      r.string("falcon.serial_2", next.serial_2) && r.string("wrist.serial", next.wrist_serial) &&
      r.number("loop.rate_hz", next.rate_hz, 500.0, 4000.0) && r.number("loop.haptic_cpu", cpu, -1.0, 1023.0) &&
      r.number("run.duration_s", next.duration_s, 0.001, 86400.0) && r.string("run.out", out) &&
      r.number("wall.offset_m", next.wall.offset_m, -0.1, 0.1) &&
      r.number("wall.stiffness_N_m", next.wall.stiffness_N_m, 0.0, 10000.0) &&
      r.number("wall.damping_N_s_m", next.wall.damping_N_s_m, 0.0, 100.0) &&
      r.number("safety.max_force_N", next.limits.max_force_N, 0.0, 20.0) &&
      r.number("safety.max_torque_Nm", next.limits.max_torque_Nm, 0.0, 5.0) &&
      r.number("safety.ramp_s", ramp_s, 0.0, 10.0) && r.only_asked();
  if (!ok) return r.status();
  if (cpu != std::floor(cpu)) return Status::error(path.string() + ": loop.haptic_cpu must be a whole number");
  next.haptic_cpu = static_cast<int>(cpu);
  if (!firmware.empty()) {
    std::filesystem::path fw(firmware);
    next.firmware = fw.is_absolute() ? fw : path.parent_path() / fw;
  }
  if (!out.empty()) next.out = out;
  next.limits.ramp = from_seconds(ramp_s);
  config = next;
  return Status::ok();
}

Status make_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::error("cannot create output folder '" + folder.string() + "': " + ec.message());
  return Status::ok();
}

}  // namespace falconry::app
