// `falconry demo coupling`: around Table 1's coupling gains, a stiffer
// coupling makes the slave trail less and the hand miss less of the tissue,
// a damper far past Table 1's buzzes, and the map marks Table 1's point.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/coupling_demo.hpp"
#include "app/demo_command.hpp"
#include "scenes/needle/needle.hpp"
#include "tests/support/temp_path.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

CouplingResult sweep(const CouplingGrid& grid) {
  CouplingOptions o;
  o.grid = grid;
  CouplingResult r;
  std::ostringstream out;
  std::string error;
  EXPECT_TRUE(run_coupling(o, r, out, error)) << error;
  return r;
}

TEST(CouplingDemo, AStifferCouplingTrailsLessAndShowsMoreOfTheTissue) {
  CouplingGrid g;
  g.stiffness_factor = {0.5, 1.0, 2.0};
  g.damping_factor = {1.0};
  const CouplingResult r = sweep(g);
  ASSERT_EQ(r.points.size(), 3u);
  for (const CouplingPoint& p : r.points) {
    EXPECT_TRUE(p.stable) << p.stiffness_N_m;
    EXPECT_TRUE(p.reached_wax) << p.stiffness_N_m << ": the insertion went through the skin";
    EXPECT_GT(p.sensor_rms_N, 0.3) << "the tissue pushed back";
  }
  EXPECT_LT(r.points[1].position_error_rms_m, 0.85 * r.points[0].position_error_rms_m);
  EXPECT_LT(r.points[2].position_error_rms_m, 0.85 * r.points[1].position_error_rms_m);
  EXPECT_LT(r.points[2].force_error_rms_N, 0.85 * r.points[0].force_error_rms_N);
  // Table 1's own: the tip within 2.5 mm of the master's target, and the hand
  // missing under half of the tissue's force
  EXPECT_NEAR(r.points[1].stiffness_N_m, scenes::NeedleConfig{}.coupling.stiffness.force, 1e-12);
  EXPECT_LT(r.points[1].position_error_rms_m, 2.5e-3);
  EXPECT_LT(r.points[1].force_error_rms_N, 0.5 * r.points[1].sensor_rms_N);
}

TEST(CouplingDemo, TenTimesTableOnesDamperOnASoftSpringBuzzes) {
  CouplingGrid g;
  g.stiffness_factor = {0.25};
  g.damping_factor = {1.0, 10.0};
  const CouplingResult r = sweep(g);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(r.points[0].stable);
  EXPECT_FALSE(r.points[1].stable) << "buzz " << r.points[1].force_buzz_N << " N, share " << r.points[1].force_buzz_share;
  EXPECT_GT(r.points[1].force_buzz_N, 5 * r.points[0].force_buzz_N);
}

TEST(CouplingDemo, TheMapMarksTableOnesPointOnBothPanels) {
  CouplingResult r;
  r.device = "emulated-dual-falcon";
  r.rate_Hz = 1000;
  r.table1_stiffness_N_m = 170;
  r.table1_damping_N_s_m = 5;
  for (double k : {85.0, 170.0, 340.0}) {
    CouplingPoint p;
    p.stiffness_N_m = k;
    p.damping_N_s_m = 5;
    p.stable = k < 300;
    r.points.push_back(p);
  }
  const auto panels = coupling_panels(r);
  ASSERT_EQ(panels.size(), 2u);
  for (const auto& panel : panels) {
    int table1 = 0, unstable = 0;
    for (const auto& s : panel.series) {
      if (s.label == "seed 000's Table 1") {
        ++table1;
        ASSERT_EQ(s.x.size(), 1u);
        EXPECT_EQ(s.x[0], 170.0);
        EXPECT_EQ(s.y[0], 5.0);
      }
      if (s.mark == engine::PlotSeries::Mark::kCross) unstable += static_cast<int>(s.x.size());
    }
    EXPECT_EQ(table1, 1);
    EXPECT_EQ(unstable, 1);
    EXPECT_EQ(panel.labels.size(), 3u) << "every point says its value";
    EXPECT_TRUE(panel.log_x && panel.log_y);
  }
}

TEST(CouplingDemo, ARealMasterIsToldToTryTheGainsInTheWindow) {
  CouplingOptions o;
  o.device = "dual-falcon";
  CouplingResult r;
  std::ostringstream out;
  std::string error;
  EXPECT_FALSE(run_coupling(o, r, out, error));
  EXPECT_NE(error.find("the window's needle scene"), std::string::npos) << error;
  DemoOptions d;
  d.name = "coupling";
  d.hand = "soft";
  d.hand_given = true;
  std::ostringstream err;
  EXPECT_EQ(run_demo(d, out, err), 2);
  EXPECT_NE(err.str().find("--hand is the zwidth demo's"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace falconry::app
