// Scene settings from their TOML files (assets/scenes/*.toml), checked key by key.
#pragma once

#include <filesystem>

#include "core/status.hpp"
#include "scenes/ball_beam/ball_beam_config.hpp"
#include "scenes/needle/needle_config.hpp"

namespace falconry::app {

Status load_ball_beam(const std::filesystem::path& path, scenes::BallBeamConfig& config);
// also checks that the arm reaches the phantom: its home above the skin and
// the bottom of the wax under it
Status load_needle(const std::filesystem::path& path, scenes::NeedleConfig& config);

}  // namespace falconry::app
