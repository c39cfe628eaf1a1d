// Falconry's configuration: a TOML file (assets/config/falconry.toml is the
// documented example), overridden by the command line. Every key is checked:
// an unknown key, a wrong type or a value out of range is an error that names
// the file, the key and what is allowed.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "app/scene_params.hpp"
#include "core/status.hpp"
#include "devices/reply_watch.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/safety.hpp"

namespace falconry::app {

// the bounds of [run] duration_s and --duration (a day), of what a run that
// keeps every tick in memory may last (a headless run, an experiment: five
// minutes), and of [loop] haptic_cpu and --haptic-cpu
inline constexpr double kMinDurationS = 0.001;
inline constexpr double kMaxDurationS = 86400.0;
inline constexpr double kMaxKeptDurationS = 300.0;
// every tick is kept (about 1.6 kB each, measured: the snapshot and the
// vector's slack): 300 s at up to 1 kHz, shorter at a faster loop, so the
// memory stays under 0.5 GB at every rate
inline double max_kept_duration_s(double rate_hz) {
  return rate_hz > 1000.0 ? kMaxKeptDurationS * 1000.0 / rate_hz : kMaxKeptDurationS;
}
inline constexpr int kMaxCpu = 1023;

struct Config {
  // [falcon]
  std::filesystem::path firmware;  // Novint's image; relative paths are from the config file
  std::string serial;              // empty: the first Falcon found
  std::string serial_2;            // the stylus' second Falcon
  std::string wrist_serial;        // [wrist] serial: the wrist controller's
  // [loop]
  double rate_hz = engine::kDefaultRateHz;
  // [loop] device_timeout_ms: how long a device may stay silent before the
  // session ends (from the second silent tick its force is zero)
  Nanos device_timeout = devices::SilencePolicy{}.timeout;
  int haptic_cpu = -1;  // >= 0: pin the haptic thread to this CPU (the renderer keeps the others)
  // [run]
  double duration_s = 10.0;
  std::filesystem::path out = "falconry-out";
  // [safety]
  engine::ForceLimits limits{};
  // [<scene>] tables: a scene's parameters over its own file ([wall]
  // stiffness_N_m, [ball-beam.feel] torque_gain), by scene name
  std::map<std::string, ParamReadings> scene_overrides;
};

// A scene's settings as a run starts it: the defaults, its shipped file, the
// configuration's [<scene>] table, then the cross-checks.
Status load_scene_settings(const scenes::SceneKind& kind, const Config& config, scenes::SceneSettings& settings);

// Reads `path` over the defaults in `config`.
Status load_config(const std::filesystem::path& path, Config& config);

// Makes the folder a run writes into (and its parents), or says why it cannot.
Status make_output_folder(const std::filesystem::path& folder);
// A command's --out: made as above and locked for this process' life, or
// refused if another Falconry process holds it (two runs into one folder would
// each say "wrote" over the other's files).
Status make_run_folder(const std::filesystem::path& folder);
// A run's output names in `folder` that a folder or a device has taken would
// fail only after the run: an error naming the first, before it.
Status check_output_names(const std::filesystem::path& folder, const std::vector<const char*>& names);
// At a failed exit: removes the folders make_output_folder made that are still
// empty (a refused run leaves nothing behind).
void remove_unused_output_folders();

// a file's next free name: recording.csv, then recording_2.csv,
// recording_3.csv, ...: the first not there yet (a recording or a demo's
// file never overwrites an earlier one)
std::string next_free_path(const std::string& path);

}  // namespace falconry::app
