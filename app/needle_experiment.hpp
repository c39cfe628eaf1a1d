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

// the start's transient, which an experiment's time plots fit their axes
// past (drawn clipped): the force ramping in (0.5 s, [safety] ramp_s) while
// the emulated hand is brought in from the homing strokes (0.5 s)
inline constexpr double kStartTransient_s = 1.0;
// the narrowest force or torque axis of a figure, in mN or mN m: a tenth of a
// newton's worth of room, so what a hand cannot feel stays a near-flat line
inline constexpr double kFigureMinSpan_mN = 20.0;
// and of a position axis, in mm
inline constexpr double kFigureMinSpan_mm = 10.0;

// the forces resisting the insertion (along the needle, toward its holder):
// the sensor's and the displayed, of a needle scene's snapshot
struct Resisting {
  double sensor_N = 0.0, shown_N = 0.0;
};
Resisting resisting(const engine::HapticSnapshot& s);

Status write_needle_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                            std::ostream& out);

}  // namespace falconry::app
