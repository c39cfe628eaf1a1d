// Gain presets: a scene's live parameters and the safety limits in a TOML
// file, saved from the panel and loaded back into it. The scene's table is
// in the same form as in a configuration ([<scene>] with the parameters'
// keys); loading checks every key and bound like any configuration file and
// changes nothing when one is wrong.
//
//   scene = "ball-beam"
//   [ball-beam.feel]
//   torque_gain = 1.0
//   [safety]
//   max_force_N = 8.9
#pragma once

#include <filesystem>

#include "core/status.hpp"
#include "engine/safety.hpp"
#include "scenes/scene.hpp"

namespace falconry::app {

Status save_preset(const std::filesystem::path& path, const scenes::Scene& scene, const scenes::ParamValues& values,
                   const engine::ForceLimits& limits);

// all or nothing: `values` and `limits` are only written when the whole file is good
Status load_preset(const std::filesystem::path& path, const scenes::Scene& scene, scenes::ParamValues& values,
                   engine::ForceLimits& limits);

}  // namespace falconry::app
