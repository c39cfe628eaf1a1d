#include "app/presets.hpp"

#include <cerrno>
#include <cstring>

#include "core/output_file.hpp"

#include <fstream>
#include <iomanip>

#include "app/scene_params.hpp"
#include "app/toml_reader.hpp"

namespace falconry::app {

namespace {
std::vector<double> limit_values(const engine::ForceLimits& l) {
  std::vector<double> v;
  for (const auto& p : engine::force_limit_params()) v.push_back(p.get(l));
  return v;
}
}  // namespace

Status save_preset(const std::filesystem::path& path, const scenes::Scene& scene, const scenes::ParamValues& values,
                   const engine::ForceLimits& limits) {
  std::ofstream f;
  errno = 0;
  {
    const OutputTarget target(path);
    if (!target.status()) return target.status();
    f.open(path);
  }
  if (!f)
    return Status::error("cannot write the preset '" + path.string() + "'" +
                         (errno ? std::string(": ") + std::strerror(errno) : std::string()) +
                         "; check that its folder exists and is writable");
  const auto& params = scene.params();
  const std::vector<double> v(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(params.size()));
  f << "# Falconry gain preset (load it from the panel)\nscene = \"" << scene.name() << "\"\n\n"
    << params_toml(params, v, scene.name(), false) << '\n'
    << params_toml(param_specs(engine::force_limit_params()), limit_values(limits), "safety", false);
  errno = 0;
  f.close();
  if (!f)
    return Status::error("writing the preset '" + path.string() + "' failed" +
                         (errno ? std::string(" (") + std::strerror(errno) + ")" : std::string()));
  return Status::ok();
}

Status load_preset(const std::filesystem::path& path, const scenes::Scene& scene, scenes::ParamValues& values,
                   engine::ForceLimits& limits) {
  TomlReader r(path);
  if (!r.ok()) return r.status();
  std::string name;
  r.string("scene", name);
  if (r.ok() && name != scene.name())
    return Status::error(path.string() + ": the preset is for the scene '" + printable(name) + "', not '" + scene.name() +
                         "'; switch scenes first");
  const ParamReadings read = read_params(r, scene.name() + ".", scene.params(), true);
  engine::ForceLimits l = limits;
  const auto& table = engine::force_limit_params();
  for (const auto& [i, v] : read_params(r, "safety.", param_specs(table), false)) table[i].set(l, v);
  r.only_asked();
  if (!r.ok()) return r.status();
  for (const auto& [i, v] : read) values[i] = v;
  limits = l;
  return Status::ok();
}

}  // namespace falconry::app
