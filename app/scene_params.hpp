// A scene's parameters in TOML, read and written through its table
// (scenes/param_table.hpp): its own settings file (assets/scenes/*.toml) has
// every parameter at its key; the user's configuration and a preset have the
// same keys in a table named for the scene ([wall], [ball-beam.feel]). Each
// value is checked against its bounds and a choice against its names; a key
// that is no parameter is an error.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/status.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::app {

class TomlReader;  // toml_reader.hpp: toml++ stays out of the headers most files include

// (index in the table, value) of each parameter read
using ParamReadings = std::vector<std::pair<std::size_t, double>>;

// The parameters `reader` holds under `prefix` ("" or "ball-beam."), of
// `specs`; `live_only` refuses the set-up ones (a preset changes only what
// can change while running). Check reader.ok() after.
ParamReadings read_params(TomlReader& reader, const std::string& prefix, const std::vector<ParamSpec>& specs,
                          bool live_only);

// the specs of a table
template <class Config>
std::vector<ParamSpec> param_specs(const std::vector<Param<Config>>& table) {
  std::vector<ParamSpec> specs;
  for (const Param<Config>& p : table) specs.push_back(p.spec);
  return specs;
}

// The scene's shipped file over its defaults; then its cross-checks. All or
// nothing: `settings` is unchanged when anything is wrong.
Status load_scene_file(const std::filesystem::path& path, scenes::SceneSettings& settings);
// the shipped file of a scene, under the assets
std::filesystem::path scene_file(const scenes::SceneKind& kind);

// TOML for these parameters and values, grouped in tables by their keys'
// sections, under the table `within` ("" for a scene's own file); with
// comments, each key is preceded by its label, bounds and origin.
std::string params_toml(const std::vector<ParamSpec>& specs, const std::vector<double>& values,
                        const std::string& within, bool comments);
// where a parameter's default comes from, in words (a seed's note names the
// seed's equation or table; a chosen one says why)
std::string origin_text(const ParamSpec& p);
// a scene's whole settings file, its defaults, as shipped
std::string scene_file_toml(const scenes::SceneKind& kind);

}  // namespace falconry::app
