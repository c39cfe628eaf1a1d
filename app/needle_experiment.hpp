// `falconry experiment needle`: seed 000's experiment, headless. A scripted
// operator on an emulated master makes N insertions of the needle into the
// phantom and withdraws it each time; the run's CSV (time, depth, master and
// slave positions, sensor and displayed force) and a picture of force against
// depth, to set beside the seed's Figs. 8 and 9, are written.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <vector>

#include "core/status.hpp"
#include "engine/snapshot.hpp"

namespace falconry::app {

// the rows' CSV and the force-against-depth picture
// the files it writes in its folder
inline constexpr const char* kNeedleCsv = "needle.csv";
inline constexpr const char* kNeedlePlot = "needle_force_depth.png";

Status write_needle_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                            std::ostream& out);

}  // namespace falconry::app
