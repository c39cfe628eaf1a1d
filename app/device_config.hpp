// Composite-device geometry and motor constants from their TOML files
// (assets/devices/dual_falcon.toml, assets/devices/falcon_wrist.toml).
#pragma once

#include <filesystem>

#include "devices/composite/dual_falcon.hpp"
#include "devices/composite/falcon_wrist.hpp"
#include "core/status.hpp"
#include "engine/virtual_fixture.hpp"

namespace falconry::app {

// The file's [constraint] section, the spherical constraint on each Falcon,
// goes into `constraint` when one is given.
Status load_dual_falcon(const std::filesystem::path& path, devices::DualFalconGeometry& geometry,
                        engine::SphericalConstraint* constraint = nullptr);
Status load_falcon_wrist(const std::filesystem::path& path, devices::WristParams& params);

// The shipped files, found beside the executable's source tree or installed assets.
std::filesystem::path asset_path(const std::filesystem::path& relative);

}  // namespace falconry::app
