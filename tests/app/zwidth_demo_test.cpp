// `falconry demo zwidth`: the measured Z-width of the emulated devices
// against Colgate and Schenkel's bound (its B = 0 boundary at 2 b / T, moving
// with the rate as long as the loop's delay is one period), the hand's
// damping growing the region, and the files a teacher gets.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/demo_command.hpp"
#include "app/zwidth_demo.hpp"
#include "tests/support/temp_path.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

// the B = 0 column only (the boundary the bound predicts), on the demo's own stiffnesses
ZWidthResult sweep_at_zero_damping(double rate_hz, const std::string& hand, const std::string& device = "emulated") {
  ZWidthOptions o;
  o.config.rate_hz = rate_hz;
  o.device = device;
  o.hand = hand;
  o.grid.damping_N_s_m = {0.0};
  ZWidthResult r;
  std::ostringstream out;
  std::string error;
  EXPECT_TRUE(run_zwidth(o, r, out, error)) << error;
  return r;
}

// within one step of the grid: the boundary lies between the last stable K and the next
void expect_within_a_grid_step(const ZWidthResult& r, double predicted_N_m) {
  EXPECT_GE(r.max_stable_K_at_B0_N_m * r.grid_step, predicted_N_m) << r.rate_Hz << " Hz, " << r.device;
  EXPECT_LE(r.max_stable_K_at_B0_N_m, predicted_N_m * r.grid_step) << r.rate_Hz << " Hz, " << r.device;
}

TEST(ZWidthDemo, TheDeviceAloneHoldsUpToTwoBOverTAtEveryRateWithAOnePeriodDelay) {
  double previous = 0.0;
  for (double rate : {500.0, 1000.0, 2000.0}) {
    const ZWidthResult r = sweep_at_zero_damping(rate, "none");
    ASSERT_EQ(r.points.size(), 17u);
    EXPECT_NEAR(r.physical_damping_N_s_m, 0.354, 0.005) << "the emulator's joint friction at the floor's centre";
    EXPECT_NEAR(r.loop_delay_s, 1.0 / rate, 1e-12) << "the reply comes within a period";
    expect_within_a_grid_step(r, r.colgate_schenkel_K_N_m(false));
    EXPECT_GT(r.max_stable_K_at_B0_N_m, previous * 1.3) << "doubling the rate moves the boundary up";
    previous = r.max_stable_K_at_B0_N_m;
    // above the boundary every K is unstable too: the boundary is one line, not noise
    bool past = false;
    for (const ZWidthPointResult& p : r.points) {
      past = past || !p.stable;
      if (past) {
        EXPECT_FALSE(p.stable) << "K = " << p.point.stiffness_N_m << " at " << rate << " Hz";
      }
    }
  }
}

TEST(ZWidthDemo, AtFourKilohertzTheReplyLatencyHoldsTheBoundaryWhereTwoKilohertzHadIt) {
  // the emulated Falcon answers 0.5 ms after a command: at 4 kHz that is two
  // periods, so the position the force is computed from is as old as at
  // 2 kHz, and the boundary does not follow 2 b / T up
  const ZWidthResult fast = sweep_at_zero_damping(4000.0, "none"), half = sweep_at_zero_damping(2000.0, "none");
  EXPECT_NEAR(fast.loop_delay_s, 0.5e-3, 1e-12);
  EXPECT_LT(fast.max_stable_K_at_B0_N_m * fast.grid_step, fast.colgate_schenkel_K_N_m(false));
  EXPECT_LE(fast.max_stable_K_at_B0_N_m, half.max_stable_K_at_B0_N_m * half.grid_step);
}

TEST(ZWidthDemo, TheStylusHasBothFalconsDampingAndItsBoundaryFollows) {
  const ZWidthResult r = sweep_at_zero_damping(1000.0, "none", "emulated-dual-falcon");
  EXPECT_NEAR(r.physical_damping_N_s_m, 2 * 0.354, 0.02);
  expect_within_a_grid_step(r, r.colgate_schenkel_K_N_m(false));
}

TEST(ZWidthDemo, AHoldingHandGrowsTheRegion) {
  const ZWidthResult none = sweep_at_zero_damping(1000.0, "none"), soft = sweep_at_zero_damping(1000.0, "soft"),
                     firm = sweep_at_zero_damping(1000.0, "firm");
  EXPECT_GT(soft.max_stable_K_at_B0_N_m, 4.0 * none.max_stable_K_at_B0_N_m) << "the soft hand adds 4 N s/m to 0.35";
  EXPECT_GT(firm.max_stable_K_at_B0_N_m, 1.8 * soft.max_stable_K_at_B0_N_m) << "the firm hand, 8 N s/m";
  // and the hand's damping is what the bound needs: never past it
  EXPECT_LE(soft.max_stable_K_at_B0_N_m, soft.colgate_schenkel_K_N_m(true));
  EXPECT_LE(firm.max_stable_K_at_B0_N_m, firm.colgate_schenkel_K_N_m(true));
}

TEST(ZWidthDemo, VirtualDampingWidensWhatTheDeviceAloneRendersStably) {
  ZWidthOptions o;
  o.grid.damping_N_s_m = {0.0, 2.0};
  ZWidthResult r;
  std::ostringstream out;
  std::string error;
  ASSERT_TRUE(run_zwidth(o, r, out, error)) << error;
  double top_at[2] = {0, 0};
  for (const ZWidthPointResult& p : r.points) {
    const int j = p.point.damping_N_s_m > 0 ? 1 : 0;
    if (p.stable) top_at[j] = std::max(top_at[j], p.point.stiffness_N_m);
  }
  EXPECT_GE(top_at[1], 1.9 * top_at[0]) << "B = 2 holds about twice the stiffness (measured 1131 against 566)";
  // the engine's passivity observer on the same contacts: every one that went
  // unstable, the wall generated energy in; the soft, damped ones it did not
  for (const ZWidthPointResult& p : r.points) {
    if (!p.stable) {
      EXPECT_FALSE(p.passive) << p.point.stiffness_N_m << ", " << p.point.damping_N_s_m;
    }
    if (p.point.damping_N_s_m > 0 && p.point.stiffness_N_m <= 200) {
      EXPECT_TRUE(p.passive) << p.point.stiffness_N_m << ": generated " << p.trial.generated_J << " of "
                             << p.trial.taken_J << " J";
    }
  }
  // yet the wall's defaults (2000 N/m, 2 N s/m) buzz on the device alone: the
  // relaxed hand's damping is what keeps them stable
  for (const ZWidthPointResult& p : r.points) {
    if (p.point.damping_N_s_m > 0 && p.point.stiffness_N_m > 2000) {
      EXPECT_FALSE(p.stable) << p.point.stiffness_N_m;
    }
  }
}

TEST(ZWidthDemo, WritesTheMapItsCsvAndASummaryWithTheFieldsTheIssueNames) {
  const fs::path dir = falconry::testing::temp("zwidth_demo");
  fs::remove_all(dir);
  DemoOptions o;
  o.config.out = dir;
  o.name = "zwidth";
  std::ostringstream out, err;
  ASSERT_EQ(run_demo(o, out, err), 0) << err.str();
  std::ifstream csv(dir / "zwidth.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("K_N_m,B_N_s_m,stable,passive,", 0), 0u) << header;
  int rows = 0, stable = 0;
  for (std::string line; std::getline(csv, line); ++rows) {
    std::istringstream fields(line);
    std::string K, B, is_stable;
    std::getline(fields, K, ',');
    std::getline(fields, B, ',');
    std::getline(fields, is_stable, ',');
    stable += is_stable == "1";
  }
  EXPECT_EQ(rows, 170);
  EXPECT_GT(stable, 20);
  EXPECT_LT(stable, 150) << "the grid reaches past the boundary at every damping it has";
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "zwidth_summary.json"));
  EXPECT_EQ(j.at("device"), "emulated");
  EXPECT_EQ(j.at("rate_Hz"), 1000.0);
  EXPECT_EQ(j.at("hand"), "none");
  EXPECT_NEAR(j.at("physical_damping_Ns_m").get<double>(), 0.354, 0.005);
  EXPECT_GT(j.at("max_stable_K_at_B0_N_m").get<double>(), 300.0);
  EXPECT_TRUE(fs::file_size(dir / "zwidth.png") > 20000) << "a picture, not an empty frame";
  EXPECT_NE(out.str().find("result: "), std::string::npos);
  // the panel reads the same map back
  ZWidthMap map;
  std::string error;
  ASSERT_TRUE(read_zwidth_map(dir, map, error)) << error;
  ASSERT_EQ(map.points.size(), 170u);
  int read_stable = 0;
  for (const ZWidthMap::Point& p : map.points) read_stable += p.stable;
  EXPECT_EQ(read_stable, stable);
  EXPECT_EQ(map.device, "emulated");
  EXPECT_EQ(map.rate_Hz, 1000.0);
  EXPECT_NEAR(map.bound_damping_N_s_m(), 0.354, 0.005);
  EXPECT_EQ(map.max_stable_K_at_B0_N_m, j.at("max_stable_K_at_B0_N_m").get<double>());
  // the wall's defaults, K 2000 and B 2: nearest in ratio is the grid's 2263 (1600 is further), at B = 2
  const ZWidthMap::Point* p = map.nearest(2000.0, 2.0);
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->K_N_m, 2262.7, 0.1);
  EXPECT_EQ(p->B_N_s_m, 2.0);
  EXPECT_EQ(map.nearest(1e6, 0.0), nullptr) << "far past the grid the map says nothing";
  EXPECT_EQ(map.nearest(2000.0, 30.0), nullptr);
  EXPECT_EQ(map.nearest(0.0, 0.0), nullptr);
  fs::remove_all(dir);
}

TEST(ZWidthMap, ABrokenMapIsSaidWithItsFileAndLineAndNoMapIsNone) {
  const fs::path dir = falconry::testing::temp("zwidth_map");
  fs::remove_all(dir);
  fs::create_directories(dir);
  ZWidthMap map;
  std::string error;
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_EQ(error, "") << "no map is not an error";
  const char* summary = R"({"device": "emulated", "rate_Hz": 1000, "hand": "firm", "physical_damping_Ns_m": 0.35,
                            "hand_damping_Ns_m": 8, "max_stable_K_at_B0_N_m": 6400})";
  std::ofstream(dir / "zwidth_summary.json") << summary;
  std::ofstream(dir / "zwidth.csv") << "K_N_m,B_N_s_m,stable,passive\n100,0,1,1\n200,0,x,1\n";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("zwidth.csv: line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("falconry demo zwidth --out"), std::string::npos) << "says how to make it again: " << error;
  EXPECT_TRUE(map.points.empty()) << "half a map is not drawn";
  std::ofstream(dir / "zwidth.csv") << "B_N_s_m,stable,passive\n0,1,1\n";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("no column K_N_m"), std::string::npos) << error;
  std::ofstream(dir / "zwidth.csv") << "passive,stable,B_N_s_m,K_N_m\n1,0,0.5,300\n";
  ASSERT_TRUE(read_zwidth_map(dir, map, error)) << "the columns by name, in any order: " << error;
  EXPECT_EQ(map.points[0].K_N_m, 300.0);
  EXPECT_FALSE(map.points[0].stable);
  EXPECT_EQ(map.bound_damping_N_s_m(), 8.35);
  // a value no device renders (a huge B once froze the panel drawing its axis)
  std::ofstream(dir / "zwidth.csv") << "K_N_m,B_N_s_m,stable,passive\n100,1e12,1,1\n";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("line 2 is not 0 < K <= 1e+06 N/m, 0 <= B <= 1000 N s/m"), std::string::npos) << error;
  // a row cut short, as a full disk leaves it
  std::ofstream(dir / "zwidth.csv") << "K_N_m,B_N_s_m,stable,passive,touched\n100,0,1,1,1\n200,0,1,1\n";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("line 3 has 4 cells of the header's 5"), std::string::npos) << error;
  // fewer points than the summary names
  std::ofstream(dir / "zwidth_summary.json") << R"({"device": "emulated", "rate_Hz": 1000, "hand": "none",
      "physical_damping_Ns_m": 0.35, "max_stable_K_at_B0_N_m": 600, "points": 170})";
  std::ofstream(dir / "zwidth.csv") << "K_N_m,B_N_s_m,stable,passive\n100,0,1,1\n";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("it holds 1 of the 170 points its summary names"), std::string::npos) << error;
  // a key of the wrong type is named
  std::ofstream(dir / "zwidth_summary.json") << R"({"device": "emulated", "rate_Hz": "fast", "hand": "none",
      "physical_damping_Ns_m": 0.35, "max_stable_K_at_B0_N_m": 600})";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("its key \"rate_Hz\" is missing or not a number from 1 to 100000"), std::string::npos) << error;
  // out of range, or not a whole count
  for (const char* bad : {R"("physical_damping_Ns_m": 1e300)", R"("points": -1)", R"("points": 169.9)",
                          R"("complete": "no")"}) {
    const bool damping = std::string(bad).find("physical") != std::string::npos;
    std::ofstream(dir / "zwidth_summary.json") << R"({"device": "emulated", "rate_Hz": 1000, "hand": "none",
        "max_stable_K_at_B0_N_m": 600, )" << (damping ? "" : R"("physical_damping_Ns_m": 0.35, )") << bad << "}";
    EXPECT_FALSE(read_zwidth_map(dir, map, error)) << bad;
    const std::string key = std::string(bad).substr(1, std::string(bad).find('"', 1) - 1);
    EXPECT_NE(error.find("its key \"" + key + "\""), std::string::npos) << bad << ": " << error;
  }
  // an editor's byte-order mark and CRLF line ends are no error
  std::ofstream(dir / "zwidth_summary.json") << R"({"device": "emulated", "rate_Hz": 1000, "hand": "none",
      "physical_damping_Ns_m": 0.35, "max_stable_K_at_B0_N_m": 600})";
  std::ofstream(dir / "zwidth.csv") << "\xEF\xBB\xBFK_N_m,B_N_s_m,stable,passive\r\n100,0,1,1\r\n";
  EXPECT_TRUE(read_zwidth_map(dir, map, error)) << error;
  std::ofstream(dir / "zwidth_summary.json") << "{\"device\": ";
  EXPECT_FALSE(read_zwidth_map(dir, map, error));
  EXPECT_NE(error.find("zwidth_summary.json: not a Z-width summary (not JSON"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(ZWidthDemo, BadInputIsRefusedBeforeAnythingRuns) {
  ZWidthOptions o;
  ZWidthResult r;
  std::ostringstream out;
  std::string error;
  o.hand = "gentle";
  EXPECT_FALSE(run_zwidth(o, r, out, error));
  EXPECT_NE(error.find("--hand must be none, soft or firm"), std::string::npos) << error;
  o.hand = "soft";
  o.device = "falcon";
  EXPECT_FALSE(run_zwidth(o, r, out, error));
  EXPECT_NE(error.find("let go of the grip"), std::string::npos) << error;
  // a force limit under what lifts the tool would hold nothing and call every contact stable
  o.device = "emulated";
  o.hand = "none";
  o.config.limits.max_force_N = 1.0;
  EXPECT_FALSE(run_zwidth(o, r, out, error));
  EXPECT_NE(error.find("at least 2 N"), std::string::npos) << error;
  DemoOptions d;
  d.name = "zwidht";
  std::ostringstream err;
  EXPECT_EQ(run_demo(d, out, err), 2);
  EXPECT_NE(err.str().find("the demos are: zwidth torque-display coupling"), std::string::npos) << err.str();
  // an output name taken by a folder is said before the sweep, not after it
  const fs::path dir = falconry::testing::temp("zwidth_taken");
  fs::remove_all(dir);
  fs::create_directories(dir / "zwidth.png");
  d.name = "zwidth";
  d.config.out = dir;
  std::ostringstream said, err2;
  EXPECT_EQ(run_demo(d, said, err2), 2);
  EXPECT_NE(err2.str().find("is there and is not a file"), std::string::npos) << err2.str();
  EXPECT_FALSE(fs::exists(dir / "zwidth.csv"));
  EXPECT_EQ(said.str().find("demo zwidth:"), std::string::npos) << "nothing ran";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace falconry::app
