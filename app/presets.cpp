#include "app/presets.hpp"

#include <fstream>
#include <iomanip>

#include "app/toml_reader.hpp"

namespace falconry::app {

namespace {
constexpr double kMaxForceBound = 20.0;  // N: above any Falcon's rating, so a typo is caught
constexpr double kMaxTorqueBound = 2.0;  // N m
}  // namespace

Status save_preset(const std::filesystem::path& path, const scenes::Scene& scene, const scenes::ParamValues& values,
                   const engine::ForceLimits& limits) {
  std::ofstream f(path);
  if (!f) return Status::error("cannot write the preset '" + path.string() + "': check that its folder exists");
  f << "# Falconry gain preset (load it from the panel)\n";
  f << "scene = \"" << scene.name() << "\"\n\n[" << scene.name() << "]\n" << std::setprecision(10);
  const auto& params = scene.params();
  for (std::size_t i = 0; i < params.size(); ++i) f << params[i].key << " = " << std::showpoint << values[i] << '\n';
  f << "\n[limits]\nmax_force_N = " << limits.max_force_N << "\nmax_torque_Nm = " << limits.max_torque_Nm
    << "\nramp_s = " << std::chrono::duration<double>(limits.ramp).count() << '\n';
  f.close();
  if (!f) return Status::error("writing the preset '" + path.string() + "' failed (disk full?)");
  return Status::ok();
}

Status load_preset(const std::filesystem::path& path, const scenes::Scene& scene, scenes::ParamValues& values,
                   engine::ForceLimits& limits) {
  TomlReader r(path);
  if (!r.ok()) return r.status();
  std::string name;
  r.string("scene", name);
  if (r.ok() && name != scene.name())
    return Status::error(path.string() + ": the preset is for the scene '" + name + "', not '" + scene.name() +
                         "'; switch scenes first");
  scenes::ParamValues v = values;
  const auto& params = scene.params();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string key = scene.name() + "." + params[i].key;
    r.number(key, v[i], params[i].min, params[i].max);
  }
  engine::ForceLimits l = limits;
  double ramp_s = std::chrono::duration<double>(l.ramp).count();
  r.number("limits.max_force_N", l.max_force_N, 0.0, kMaxForceBound);
  r.number("limits.max_torque_Nm", l.max_torque_Nm, 0.0, kMaxTorqueBound);
  r.number("limits.ramp_s", ramp_s, 0.0, 10.0);
  r.only_asked();
  if (!r.ok()) return r.status();
  l.ramp = from_seconds(ramp_s);
  values = v;
  limits = l;
  return Status::ok();
}

}  // namespace falconry::app
