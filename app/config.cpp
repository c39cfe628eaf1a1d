#include "app/config.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "app/toml_reader.hpp"
#include "scenes/registry.hpp"

namespace falconry::app {

Status load_config(const std::filesystem::path& path, Config& config) {
  TomlReader r(path);
  // read into a copy: a file that fails half-way changes nothing
  Config next = config;
  std::string firmware, out;
  bool out_given = false;
  double cpu = next.haptic_cpu;
  double device_timeout_ms = 1e-6 * double(next.device_timeout.count());
  const bool ok =
      r.string("falcon.firmware", firmware) && r.string("falcon.serial", next.serial) &&
      r.string("falcon.serial_2", next.serial_2) && r.string("wrist.serial", next.wrist_serial) &&
      r.number("loop.rate_hz", next.rate_hz, engine::kMinRateHz, engine::kMaxRateHz) && r.number("loop.haptic_cpu", cpu, -1.0, kMaxCpu) &&
      r.number("loop.device_timeout_ms", device_timeout_ms, 5.0, 60000.0) &&
      r.number("run.duration_s", next.duration_s, kMinDurationS, kMaxDurationS) && r.string("run.out", out, &out_given) &&
      true;
  if (!ok) return r.status();
  const auto& limits = engine::force_limit_params();
  for (const auto& [i, v] : read_params(r, "safety.", param_specs(limits), false)) limits[i].set(next.limits, v);
  if (!r.ok()) return r.status();
  // each scene's table, checked against its parameters and with its own file
  next.scene_overrides.clear();
  for (const scenes::SceneKind& kind : scenes::scene_kinds()) {
    if (!r.has_table(kind.name)) continue;
    const auto settings = kind.defaults();
    const ParamReadings read = read_params(r, kind.name + ".", settings->specs(), false);
    if (!r.ok()) return r.status();
    next.scene_overrides[kind.name] = read;
    if (Status s = load_scene_settings(kind, next, *settings); !s) return Status::error(path.string() + ": " + s.message());
  }
  // a table that is neither one read above nor a scene's: say which there are
  for (const std::string& key : r.root_keys()) {
    if (const auto dot = key.find('.'); dot != std::string::npos) {
      return Status::error("configuration '" + path.string() + "': \"" + printable(key) +
                           "\" is one quoted key, not a path; write it as [" + printable(key.substr(0, dot)) + "] " +
                           printable(key.substr(dot + 1)) + " = ...");
    }
    if (!r.tables_read().count(key) && !scenes::find_scene(key)) {
      std::string tables;
      for (const std::string& t : r.tables_read()) tables += " [" + t + "]";
      for (const std::string& n : scenes::scene_names()) tables += " [" + n + "]";
      return Status::error("configuration '" + path.string() + "': unknown table or key '" + printable(key) +
                           "'; the tables are" + tables);
    }
  }
  if (!r.only_asked()) return r.status();
  if (cpu != std::floor(cpu)) return Status::error(path.string() + ": loop.haptic_cpu must be a whole number");
  next.haptic_cpu = static_cast<int>(cpu);
  next.device_timeout = from_seconds(1e-3 * device_timeout_ms);
  if (!firmware.empty()) {
    std::filesystem::path fw(firmware);
    next.firmware = fw.is_absolute() ? fw : path.parent_path() / fw;
  }
  for (const auto& [key, value] : {std::pair<const char*, const std::string&>{"run.out", out}, {"falcon.firmware", firmware}}) {
    if (has_control_character(value))
      return Status::error("configuration '" + path.string() + "': " + key + " = \"" + printable(value) +
                           "\" holds a control character; give a path without one");
  }
  if (out_given && out.find_first_not_of(' ') == std::string::npos)
    return Status::error("configuration '" + path.string() + "': run.out needs a path (got '" + out + "')");
  if (!out.empty()) next.out = out;
  config = next;
  return Status::ok();
}

Status load_scene_settings(const scenes::SceneKind& kind, const Config& config, scenes::SceneSettings& settings) {
  std::unique_ptr<scenes::SceneSettings> next = settings.clone();
  if (!kind.file.empty()) {
    if (Status s = load_scene_file(scene_file(kind), *next); !s) return s;
  }
  if (const auto it = config.scene_overrides.find(kind.name); it != config.scene_overrides.end()) {
    for (const auto& [i, v] : it->second) next->set(i, v);
    if (const std::string why = next->check(); !why.empty())
      return Status::error("the configuration's [" + kind.name + "] table: " + why);
  }
  for (std::size_t i = 0; i < next->specs().size(); ++i) settings.set(i, next->get(i));
  return Status::ok();
}

Status make_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Status::error("cannot create output folder '" + folder.string() + "': " + ec.message());
  // before any device moves: a file must be writable there
  const auto probe = folder / ".falconry-write-test";
  errno = 0;
  std::ofstream f(probe);
  if (!f) {
    return Status::error("cannot write in output folder '" + folder.string() + "'" +
                         (errno ? std::string(": ") + std::strerror(errno) : std::string()) +
                         "; choose another with --out");
  }
  f.close();
  std::filesystem::remove(probe, ec);
  return Status::ok();
}

}  // namespace falconry::app
