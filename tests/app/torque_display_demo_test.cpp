// `falconry demo torque-display`: the ball and beam's display gain raises the
// torque the scripted player feels in proportion until the device's torque
// limit cuts it; a still hand over a centred ball feels none at any gain.
#include <gtest/gtest.h>

#include <sstream>

#include "app/torque_display_demo.hpp"

namespace falconry::app {
namespace {

TEST(TorqueDisplayDemo, TheGainScalesTheTorqueUntilTheLimitCutsIt) {
  TorqueDisplayOptions o;
  o.gains = {0.0, 1.0, 2.0, 5.0};
  o.seconds = 8.0;
  TorqueDisplayResult r;
  std::ostringstream out;
  std::string error;
  ASSERT_TRUE(run_torque_display(o, r, out, error)) << error;
  ASSERT_EQ(r.runs.size(), 8u);
  const TorqueDisplayRun* scripted[4];
  for (int i = 0; i < 4; ++i) scripted[i] = &r.runs[static_cast<std::size_t>(i)];
  EXPECT_LT(scripted[0]->torque_rms_Nm, 1e-3) << "gain 0 shows nothing";
  EXPECT_NEAR(scripted[2]->torque_rms_Nm / scripted[1]->torque_rms_Nm, 2.0, 0.3) << "in proportion below the limit";
  EXPECT_EQ(scripted[1]->limited_fraction, 0.0);
  EXPECT_GT(scripted[3]->limited_fraction, 0.5) << "at 5 the limit cuts most ticks";
  EXPECT_LE(scripted[3]->torque_rms_Nm, r.torque_limit_Nm + 1e-9);
  for (const TorqueDisplayRun& x : r.runs) {
    EXPECT_EQ(x.falls, 0) << x.hand << " at " << x.gain << ": the hand holds the plate";
    if (x.hand == "still") {
      EXPECT_LT(x.torque_rms_Nm, 1e-3) << "a ball at rest at the centre pushes on nothing, at " << x.gain;
    }
  }
}

TEST(TorqueDisplayDemo, RefusesWhatItCannotMeasure) {
  TorqueDisplayOptions o;
  TorqueDisplayResult r;
  std::ostringstream out;
  std::string error;
  o.device = "emulated";
  EXPECT_FALSE(run_torque_display(o, r, out, error));
  EXPECT_NE(error.find("a single Falcon shows the ball's torque as a force"), std::string::npos) << error;
  o.device = "emulated-falcon-wrist";
  o.gains = {7.0};
  EXPECT_FALSE(run_torque_display(o, r, out, error));
  EXPECT_NE(error.find("within 0 to 6"), std::string::npos) << error;
}

}  // namespace
}  // namespace falconry::app
