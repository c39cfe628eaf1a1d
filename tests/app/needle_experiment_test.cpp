// `falconry experiment needle` end to end on emulated masters and the
// simulated clock: both schemes stay stable through 20 s of scripted
// insertions at Table 1's gains and show the skin's peak and its drop, a
// second insertion through the same hole peaks lower, every kind of master
// drives the slave, and bad input is exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "app/config.hpp"
#include "app/device_config.hpp"
#include "app/experiment_command.hpp"
#include "app/session.hpp"
#include "engine/virtual_fixture.hpp"
#include "scenes/needle/needle.hpp"
#include "scenes/needle/needle_player.hpp"
#include "tests/support/temp_path.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

using falconry::testing::temp;

struct Insertion {
  double peak_N = 0.0, peak_depth_m = 0.0, after_N = 1e9, deepest_m = 0.0;
};

struct NeedleRun {
  int rows = 0;
  int faults = 0;
  int coupled_rows = 0;
  double max_displayed_N = 0.0, max_speed_m_s = 0.0, end_displayed_N = 0.0;
  double max_displayed_Nm = 0.0;
  // the displayed torque's part above about 30 Hz (what is left after a 33 ms
  // moving average), rms over the run: a buzz in the hand
  double torque_buzz_Nm = 0.0;
  std::vector<Insertion> insertions;
};

NeedleRun read_needle_csv(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string name;
    for (std::size_t i = 0; std::getline(ss, name, ','); ++i) col[name] = i;
  }
  NeedleRun r;
  double last_t = -1, last_z = 0;
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(cell == "coupled" ? 1.0 : cell == "uncoupled" ? 0.0 : std::stod(cell));
    rows.push_back(v);
  }
  {
    std::vector<Vec3> t;
    for (const auto& v : rows)
      t.emplace_back(v[col.at("displayed_tx_Nm")], v[col.at("displayed_ty_Nm")], v[col.at("displayed_tz_Nm")]);
    constexpr std::size_t kHalf = 16;
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = kHalf; i + kHalf < t.size(); ++i) {
      Vec3 mean = Vec3::Zero();
      for (std::size_t j = i - kHalf; j <= i + kHalf; ++j) mean += t[j];
      sum += (t[i] - mean / (2 * kHalf + 1)).squaredNorm();
      ++n;
      r.max_displayed_Nm = std::max(r.max_displayed_Nm, t[i].norm());
    }
    r.torque_buzz_Nm = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  }
  for (const auto& v : rows) {
    ++r.rows;
    r.faults += static_cast<int>(v[col.at("slave_fault")]);
    r.coupled_rows += v[col.at("scheme")] == 1.0;
    const double shown = std::hypot(v[col.at("displayed_fx_N")], v[col.at("displayed_fy_N")], v[col.at("displayed_fz_N")]);
    r.max_displayed_N = std::max(r.max_displayed_N, shown);
    r.end_displayed_N = shown;
    const double t = v[col.at("t_s")], z = v[col.at("slave_z_m")];
    if (last_t >= 0 && t > last_t) r.max_speed_m_s = std::max(r.max_speed_m_s, std::abs(z - last_z) / (t - last_t));
    last_t = t;
    last_z = z;
    const int p = static_cast<int>(v[col.at("penetration")]);
    if (p == 0) continue;
    if (static_cast<int>(r.insertions.size()) < p) r.insertions.resize(static_cast<std::size_t>(p));
    Insertion& in = r.insertions[static_cast<std::size_t>(p - 1)];
    const double depth = v[col.at("depth_m")], force = v[col.at("sensor_axial_N")];
    if (depth > in.deepest_m) {
      in.deepest_m = depth;
      if (force > in.peak_N) {
        in.peak_N = force;
        in.peak_depth_m = depth;
      }
    }
  }
  // after the peak: the least force in the next 2 mm on the way in (before
  // the deepest row: on the way out the friction turns round)
  std::vector<std::size_t> deepest_row(r.insertions.size(), 0);
  std::vector<double> deepest(r.insertions.size(), -1.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int p = static_cast<int>(rows[i][col.at("penetration")]);
    if (p > 0 && rows[i][col.at("depth_m")] > deepest[static_cast<std::size_t>(p - 1)]) {
      deepest[static_cast<std::size_t>(p - 1)] = rows[i][col.at("depth_m")];
      deepest_row[static_cast<std::size_t>(p - 1)] = i;
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int p = static_cast<int>(rows[i][col.at("penetration")]);
    if (p == 0 || i > deepest_row[static_cast<std::size_t>(p - 1)]) continue;
    Insertion& in = r.insertions[static_cast<std::size_t>(p - 1)];
    const double depth = rows[i][col.at("depth_m")];
    if (depth > in.peak_depth_m && depth < in.peak_depth_m + 0.002)
      in.after_N = std::min(in.after_N, rows[i][col.at("sensor_axial_N")]);
  }
  return r;
}

ExperimentOptions needle(const std::string& name) {
  ExperimentOptions o;
  o.experiment = "needle";
  o.config.out = temp(name);
  fs::remove_all(o.config.out);
  return o;
}

TEST(NeedleExperiment, BothSchemesStayStableThrough20SecondsOfInsertionsAtTableOneGains) {
  for (const char* scheme : {"uncoupled", "coupled"}) {
    ExperimentOptions o = needle(scheme);
    o.scheme = scheme;
    o.plan.penetrations = 2;  // 2 x 9.0 s and the settling: 20.5 s
    std::ostringstream out, err;
    ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
    const NeedleRun r = read_needle_csv(o.config.out / "needle.csv");
    EXPECT_GE(r.rows, 20000) << scheme;
    ASSERT_EQ(r.insertions.size(), 2u) << scheme << '\n' << out.str();
    for (const Insertion& in : r.insertions) {
      EXPECT_GT(in.deepest_m, 0.015) << scheme << ": through the skin, well into the wax";
      EXPECT_GT(in.peak_N, 1.3) << scheme << ": the skin holds to its puncture force (1.5 N)";
      EXPECT_LT(in.after_N, 0.7 * in.peak_N) << scheme << ": and the force drops by 30 % or more once through";
      EXPECT_GT(in.after_N, 0.1) << scheme << ": to the wax's friction and cutting, still resisting";
    }
    EXPECT_EQ(r.faults, 0) << scheme;
    EXPECT_EQ(r.coupled_rows, std::string(scheme) == "coupled" ? r.rows : 0) << scheme << ": from the first tick";
    EXPECT_LT(r.max_displayed_N, 2.5) << scheme << ": nothing grows";
    // the coupled scheme's torque: Table 1's rotational damper on the
    // master's rate buzzed at 67 Hz, 0.13-0.16 N m rms, at the 0.25 N m limit;
    // the second insertion's 15 degree lean turns the hand on purpose
    EXPECT_LT(r.max_displayed_Nm, 0.2) << scheme << ": the torque stays under the 0.25 N m limit";
    if (std::string(scheme) == "coupled") {
      EXPECT_GT(r.max_displayed_Nm, 0.05) << "the lean's turn is felt through the coupling";
    }
    EXPECT_LT(r.torque_buzz_Nm, 0.005) << scheme << ": and carries no buzz";
    EXPECT_LT(r.max_speed_m_s, 0.1) << scheme << ": the slave never lurches (the script moves at 6 and 15 mm/s)";
    EXPECT_LT(r.end_displayed_N, 0.1) << scheme << ": out of the phantom at the end, at rest";
    EXPECT_TRUE(fs::exists(o.config.out / "needle_force_depth.png"));
    fs::remove_all(o.config.out);
  }
}

// The sites are laid out so that no insertion takes a Falcon of the stylus
// out of its spherical constraint (the shipped sphere: 13 mm of reach toward
// the user from each Falcon's centre): the constraint is inactive throughout,
// once the hand has come in from homing. A grid centred on the phantom took
// the third insertion 0.5 mm over Falcon 2's edge for 4 s.
TEST(NeedleExperiment, NoInsertionTakesAFalconOutOfItsSphere) {
  devices::DualFalconGeometry geometry;
  engine::SphericalConstraint sphere;
  ASSERT_TRUE(load_dual_falcon(asset_path("devices/dual_falcon.toml"), geometry, &sphere));
  scenes::NeedlePlan plan;
  plan.penetrations = 7;  // a row of five and two of the next
  SessionOptions so;
  so.clock = "simulated";
  so.request_realtime = false;
  so.config.out = temp("needle_sphere");
  so.keep_every = 1;
  so.duration = from_seconds(scenes::needle_plan_seconds(plan));
  so.script_for = [plan](scenes::Scene& scene) {
    return scenes::needle_player(static_cast<scenes::NeedleScene&>(scene), plan);
  };
  so.adjust_settings = [](scenes::SceneSettings& s) { s.set(*s.find("teleoperation.scheme"), 1.0); };
  Session session(so);
  std::string error;
  ASSERT_TRUE(session.open("needle", "emulated-dual-falcon", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  while (session.running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  session.close();
  int outside = 0, rows = 0;
  double deepest = 0.0;
  for (const engine::HapticSnapshot& s : session.kept()) {
    if (s.t_s < plan.settle_s) continue;  // the hand coming in from the homing strokes
    ++rows;
    for (const Vec3& p : s.falcon_position_m) outside += !sphere.force_N(p).isZero();
    deepest = std::max(deepest, engine::read_view_member(s, &scenes::NeedleView::depth_m));
  }
  EXPECT_GT(rows, 50000);
  EXPECT_GT(deepest, 0.015) << "the insertions went in";
  EXPECT_EQ(outside, 0) << "Falcon ticks outside their spheres";
}

TEST(NeedleExperiment, ASecondInsertionThroughTheSameHolePeaksLower) {
  ExperimentOptions o = needle("same_site");
  o.plan.penetrations = 2;
  o.plan.same_site = true;
  std::ostringstream out, err;
  ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
  const NeedleRun r = read_needle_csv(o.config.out / "needle.csv");
  ASSERT_EQ(r.insertions.size(), 2u);
  EXPECT_GT(r.insertions[0].peak_N, 1.3);
  EXPECT_LT(r.insertions[1].peak_N, 0.6 * r.insertions[0].peak_N) << "no skin to puncture the second time";
  fs::remove_all(o.config.out);
}

TEST(NeedleExperiment, EveryKindOfMasterDrivesTheSlave) {
  for (const char* device : {"emulated", "emulated-falcon-wrist"}) {
    ExperimentOptions o = needle(device);
    o.device = device;
    o.plan.penetrations = 1;
    std::ostringstream out, err;
    ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
    const NeedleRun r = read_needle_csv(o.config.out / "needle.csv");
    ASSERT_EQ(r.insertions.size(), 1u) << device;
    EXPECT_GT(r.insertions[0].deepest_m, 0.015) << device;
    EXPECT_GT(r.insertions[0].peak_N, 1.3) << device;
    EXPECT_EQ(r.faults, 0) << device;
    fs::remove_all(o.config.out);
  }
}

// without --scheme the configuration's scheme stands (the flag's default
// overrode it, and the run said "uncoupled")
TEST(NeedleExperiment, TheConfigurationsSchemeStandsWithoutTheFlag) {
  ExperimentOptions o = needle("config_scheme");
  o.plan.penetrations = 1;
  std::ostringstream out, err;
  const fs::path file = temp("config_scheme.toml");
  std::ofstream(file) << "[needle.teleoperation]\nscheme = \"coupled\"\n";
  ASSERT_TRUE(load_config(file, o.config));
  ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("coupled scheme"), std::string::npos) << out.str();
  const NeedleRun r = read_needle_csv(o.config.out / "needle.csv");
  EXPECT_EQ(r.coupled_rows, r.rows) << "every row coupled";
  fs::remove_all(o.config.out);
  fs::remove(file);
}

TEST(NeedleExperiment, BadInputIsExitCodeTwo) {
  ExperimentOptions o = needle("bad");
  std::ostringstream out, err;
  o.scheme = "sideways";
  EXPECT_EQ(run_experiment(o, out, err), 2);
  EXPECT_NE(err.str().find("--scheme"), std::string::npos) << err.str();
  o.scheme = "coupled";
  o.plan.penetrations = 0;
  EXPECT_EQ(run_experiment(o, out, err), 2);
  o.plan.penetrations = 1;
  o.device = "dual-falcon";  // real hardware cannot be held by a script
  EXPECT_EQ(run_experiment(o, out, err), 2);
  EXPECT_FALSE(fs::exists(o.config.out / "needle.csv"));
  fs::remove_all(o.config.out);
}

}  // namespace
}  // namespace falconry::app
