// `falconry experiment needle`: seed 000's experiment, headless. A scripted
// operator on an emulated master makes N insertions of the needle into the
// phantom and withdraws it each time; the run's CSV (time, depth, master and
// slave positions, sensor and displayed force) and a picture of force against
// depth, to set beside the seed's Figs. 8 and 9, are written.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <vector>

#include "devices/emulation/operator_hand.hpp"
#include "core/status.hpp"
#include "engine/snapshot.hpp"

namespace falconry::scenes {
class NeedleScene;
}

namespace falconry::app {

// What the scripted operator does (chosen: a slow insertion, of the speeds
// needle-insertion studies use, and a quicker withdrawal).
struct NeedlePlan {
  int penetrations = 2;
  bool same_site = false;        // every insertion through the first hole, or each at a new site
  double depth_m = 0.025;        // the commanded tip's deepest, below the skin
  double above_m = 0.008;        // where each insertion starts, above the skin
  double spacing_m = 0.012;      // between sites (a 5 x 5 grid at most)
  double insert_m_s = 0.006;
  double withdraw_m_s = 0.015;
  double move_s = 1.0;           // from one site to the next, above the skin
  double hold_s = 0.3;           // at the bottom
  double settle_s = 1.0;         // still, at the start and at the end
};

// the plan's length, from the first command to the end of the last settle
double needle_plan_seconds(const NeedlePlan& plan);
// the site of insertion i, on the skin (slave side, world)
Vec3 needle_site(const scenes::NeedleScene& scene, const NeedlePlan& plan, int i);
// the scripted operator (it runs on the haptic thread, as the scene does)
devices::PoseTrajectory needle_player(scenes::NeedleScene& scene, const NeedlePlan& plan);

// the rows' CSV and the force-against-depth picture
Status write_needle_results(const std::filesystem::path& folder, const std::vector<engine::HapticSnapshot>& rows,
                            std::ostream& out);

}  // namespace falconry::app
