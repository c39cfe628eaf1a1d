// The scripted operator of the needle insertion: a plan of insertions at
// sites over the phantom (headless runs, the experiment).
#pragma once

#include "core/eigen_types.hpp"
#include "devices/emulation/operator_hand.hpp"

namespace falconry::scenes {

class NeedleScene;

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
  // every second insertion enters this far from vertical, its tip leaning
  // toward the user (about -y), the hand turned so that, through k's
  // quaternion scaling, the needle leans so: the rotational gains, the
  // coupling's twist and the sensor's torque all carry it (chosen: 15
  // degrees, a common oblique entry; 0 keeps every insertion vertical).
  // That way the stylus' upper Falcon moves away from the user-side edge of
  // its sphere; leaning away took it 4 s outside.
  double tilt_rad = 0.26;
};

// the plan's length, from the first command to the end of the last settle
double needle_plan_seconds(const NeedlePlan& plan);
// the site of insertion i, on the skin (slave side, world)
Vec3 needle_site(const NeedleScene& scene, const NeedlePlan& plan, int i);
// the needle's lean for insertion i (world): identity, or tilt_rad about -y
Eigen::Quaterniond needle_tilt(const NeedlePlan& plan, int i);
// the scripted operator (it runs on the haptic thread, as the scene does)
devices::PoseTrajectory needle_player(NeedleScene& scene, const NeedlePlan& plan);

}  // namespace falconry::scenes
