// The closed-loop check: every scene (the needle in both schemes) on every
// emulated device under every kind of hand (app/feel_matrix.hpp), 20 simulated seconds at the shipped
// gains, judged on what the hand gets. `bench/feel_matrix` prints the table.
#include <gtest/gtest.h>

#include <string>

#include "app/feel_matrix.hpp"

namespace falconry::app {
namespace {

TEST(Feel, EverySceneOnEveryDeviceUnderEveryHandIsCalmBoundedAndDoesItsJob) {
  int runs = 0;
  for (const FeelCase& c : feel_cases()) {
    const std::string& scene = c.scene;
    for (const std::string& device : feel_devices()) {
      for (FeelHand hand : feel_hands()) {
        const FeelResult r = run_feel(c, device, hand);
        const std::string what = c.label() + " on " + device + ", " + r.hand + " hand";
        ASSERT_TRUE(r.error.empty()) << what << ": " << r.error;
        ++runs;
        EXPECT_GT(r.ticks, 19000) << what;
        // the device's limit clips the wrench in at most 1 % of the ticks
        EXPECT_LT(r.limited_fraction, 0.01) << what;
        // no sustained oscillation: above 30 Hz under 10 % of the power (or imperceptible)
        EXPECT_FALSE(buzzes(r)) << what << ": force buzz " << r.force_buzz_N << " N (" << 100 * r.force_buzz_share
                                << " %), torque buzz " << r.torque_buzz_Nm << " N m ("
                                << 100 * r.torque_buzz_share << " %)";
        // the energy the device puts into the hand stays bounded (a wall 2000
        // N/m stores 25 mJ at 5 mm; an unstable loop pumps joules)
        EXPECT_LT(r.max_energy_J, 0.2) << what;
        if (scene == "ball-beam" && (hand == FeelHand::kStill || hand == FeelHand::kScripted)) {
          EXPECT_EQ(r.falls, 0) << what;
          EXPECT_TRUE(r.ball_dropped) << what << ": a ball was in play";
        }
        if (scene == "needle" && hand == FeelHand::kScripted) {
          EXPECT_EQ(r.insertions, 2) << what;
          EXPECT_EQ(r.insertions_in_wax, 2) << what << ": through the skin into the wax, every time";
        }
        // the wall is reached on every device (the wrist's tool once rested
        // 35 mm toward the user, and the wall was out of reach)
        if (scene == "wall" && hand != FeelHand::kStill) {
          EXPECT_GT(r.force_rms_N, 0.5) << what;
        }
        if (hand == FeelHand::kStill) {
          EXPECT_LT(r.force_rms_N, 0.05) << what << ": calm at rest";
        }
      }
    }
  }
  EXPECT_EQ(runs, 48) << "4 cases (the needle in both schemes), 3 devices, 4 hands";
}

}  // namespace
}  // namespace falconry::app
