#include "app/config.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include "app/toml_reader.hpp"
#include "core/output_file.hpp"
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
  for (const auto& [key, value] : {std::pair<const char*, const std::string&>{"run.out", out}, {"falcon.firmware", firmware},
                                    {"falcon.serial", next.serial}, {"falcon.serial_2", next.serial_2},
                                    {"wrist.serial", next.wrist_serial}}) {
    if (has_control_character(value))
      return Status::error("configuration '" + path.string() + "': " + key + " = \"" + printable(value) +
                           "\" holds a control character; write it without one");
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

namespace {
// the folders make_output_folder made, the deepest last
std::vector<std::filesystem::path>& made_folders() {
  static std::vector<std::filesystem::path> made;
  return made;
}
// this process' lock on `folder`, taken once and held to its end
Status lock_output_folder(const std::filesystem::path& folder) {
  static std::map<std::string, int> held;  // canonical folder -> its descriptor
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  std::error_code ec;
  const std::string key = std::filesystem::canonical(folder, ec).string();
  if (ec || held.count(key)) return Status::ok();
  const int fd = ::open(key.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Status::ok();  // written into above: the lock is the extra, not the test
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return Status::error("another Falconry run is writing into '" + folder.string() +
                         "'; wait for it to end, or give this one another --out");
  }
  held.emplace(key, fd);
  return Status::ok();
}

}  // namespace

Status make_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  // the folders that are not there yet, from the outermost in
  std::vector<std::filesystem::path> missing;
  for (std::filesystem::path p = folder; !p.empty() && !std::filesystem::exists(p, ec); p = p.parent_path()) {
    missing.insert(missing.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(folder, ec);
  for (const auto& p : missing)
    if (std::filesystem::is_directory(p, ec)) made_folders().push_back(p);
  if (ec)
    return Status::error("cannot create output folder '" + folder.string() + "': " + ec.message() +
                         "; choose another with --out");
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

Status check_output_names(const std::filesystem::path& folder, const std::vector<const char*>& names) {
  for (const char* name : names) {
    std::error_code ec;
    const auto path = folder / name;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
      std::string m = "'";  // appended, not one expression: GCC 12's -Wrestrict misfires on the latter at -O3
      m += path.string();
      m += "' is there and is not a file; move it or choose another --out";
      return Status::error(m);
    }
    // a link to nowhere: written through, it fails only when the file is written (a table: after every run)
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)) && !std::filesystem::exists(path, ec)) {
      const std::filesystem::path target = std::filesystem::read_symlink(path, ec);
      const std::filesystem::path where = (target.is_absolute() ? target : path.parent_path() / target).parent_path();
      if (!std::filesystem::is_directory(where, ec)) {
        std::string m = "'";
        m += path.string();
        m += "' is a link to '";
        m += target.string();
        m += "', whose folder is not there; remove the link or choose another --out";
        return Status::error(m);
      }
    }
  }
  return Status::ok();
}

Status make_run_folder(const std::filesystem::path& folder) {
  if (Status s = make_output_folder(folder); !s) return s;
  // a named pipe among the files a run writes would be found only when it
  // is written (a plot: after the whole run): refused before anything moves
  if (Status s = hold_output_targets(folder); !s) return s;
  return lock_output_folder(folder);
}

void remove_unused_output_folders() {
  std::error_code ec;
  // the deepest first; a folder with anything in it stays (remove() takes only an empty one)
  for (auto it = made_folders().rbegin(); it != made_folders().rend(); ++it)
    if (std::filesystem::is_empty(*it, ec)) std::filesystem::remove(*it, ec);
  made_folders().clear();
}

std::string next_free_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  std::string stem = p.stem().string();
  if (const auto u = stem.rfind('_'); u != std::string::npos && u + 1 < stem.size() &&
                                      stem.find_first_not_of("0123456789", u + 1) == std::string::npos)
    stem.resize(u);
  for (int i = 2; i < 100000; ++i) {
    const fs::path next = p.parent_path() / (stem + "_" + std::to_string(i) + p.extension().string());
    std::error_code ec;
    if (!fs::exists(next, ec)) return next.string();
  }
  return path;
}

}  // namespace falconry::app
