#include "app/config.hpp"

#include <cmath>
#include <set>
#include <toml++/toml.h>

namespace falconry::app {

namespace {

struct Reader {
  const toml::table& root;
  std::string file;
  std::string error;

  bool fail(const std::string& message) {
    if (error.empty()) error = "configuration '" + file + "': " + message;
    return false;
  }

  bool number(const char* section, const char* key, double& out, double min, double max) {
    const toml::node* n = root.at_path(std::string(section) + "." + key).node();
    if (!n) return true;
    const auto v = n->value<double>();
    if (!v || !(n->is_integer() || n->is_floating_point())) {
      return fail(std::string(section) + "." + key + " must be a number");
    }
    if (!std::isfinite(*v) || *v < min || *v > max) {
      return fail(std::string(section) + "." + key + " = " + std::to_string(*v) + " is outside " +
                  std::to_string(min) + " .. " + std::to_string(max));
    }
    out = *v;
    return true;
  }

  bool string(const char* section, const char* key, std::string& out) {
    const toml::node* n = root.at_path(std::string(section) + "." + key).node();
    if (!n) return true;
    if (!n->is_string()) return fail(std::string(section) + "." + key + " must be a string");
    out = *n->value<std::string>();
    return true;
  }

  // every section and key must be one we know: a typo is an error, not a silent default
  bool only_known(const std::set<std::string>& known) {
    for (const auto& [section, node] : root) {
      const std::string name(section.str());
      const toml::table* t = node.as_table();
      if (!t) return fail("'" + name + "' must be a [section]");
      for (const auto& [key, value] : *t) {
        const std::string full = name + "." + std::string(key.str());
        if (!known.count(full)) return fail("unknown key '" + full + "' (see assets/config/falconry.toml)");
      }
    }
    return true;
  }
};

}  // namespace

Status load_config(const std::filesystem::path& path, Config& config) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      return Status::error("configuration file '" + path.string() + "' does not exist");
    }
    return Status::error("configuration '" + path.string() + "', line " + std::to_string(where.line) +
                         ", column " + std::to_string(where.column) + ": " + std::string(e.description()));
  }
  // read into a copy: a file that fails half-way changes nothing
  Config next = config;
  Reader r{root, path.string(), {}};
  std::string firmware, out;
  double ramp_s = to_seconds(next.limits.ramp);
  const bool ok =
      r.only_known({"falcon.firmware", "falcon.serial", "loop.rate_hz", "run.duration_s", "run.out",
                    "wall.offset_m", "wall.stiffness_N_m", "wall.damping_N_s_m", "safety.max_force_N",
                    "safety.ramp_s"}) &&
      r.string("falcon", "firmware", firmware) && r.string("falcon", "serial", next.serial) &&
      r.number("loop", "rate_hz", next.rate_hz, 500.0, 4000.0) &&
      r.number("run", "duration_s", next.duration_s, 0.001, 86400.0) && r.string("run", "out", out) &&
      r.number("wall", "offset_m", next.wall.offset_m, -0.1, 0.1) &&
      r.number("wall", "stiffness_N_m", next.wall.stiffness_N_m, 0.0, 10000.0) &&
      r.number("wall", "damping_N_s_m", next.wall.damping_N_s_m, 0.0, 100.0) &&
      r.number("safety", "max_force_N", next.limits.max_force_N, 0.0, 20.0) &&
      r.number("safety", "ramp_s", ramp_s, 0.0, 10.0);
  if (!ok) return Status::error(r.error);
  if (!firmware.empty()) {
    std::filesystem::path fw(firmware);
    next.firmware = fw.is_absolute() ? fw : path.parent_path() / fw;
  }
  if (!out.empty()) next.out = out;
  next.limits.ramp = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(ramp_s));
  config = next;
  return Status::ok();
}

}  // namespace falconry::app
