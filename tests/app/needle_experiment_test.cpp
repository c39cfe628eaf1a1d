// `falconry experiment needle` end to end on emulated masters and the
// simulated clock: both schemes stay stable through 20 s of scripted
// insertions at Table 1's gains and show the skin's peak and its drop, a
// second insertion through the same hole peaks lower, every kind of master
// drives the slave, and bad input is exit code 2. And needle.toml: the
// shipped file is the defaults, a bad one changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/experiment_command.hpp"
#include "app/scene_config.hpp"
#include "app/session.hpp"
#include "engine/virtual_fixture.hpp"
#include "scenes/needle/needle.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("falconry_needle_" + name); }

struct Insertion {
  double peak_N = 0.0, peak_depth_m = 0.0, after_N = 1e9, deepest_m = 0.0;
};

struct NeedleRun {
  int rows = 0;
  int faults = 0;
  int coupled_rows = 0;
  double max_displayed_N = 0.0, max_speed_m_s = 0.0, end_displayed_N = 0.0;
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
    EXPECT_LT(r.max_speed_m_s, 0.1) << scheme << ": the slave never lurches (the script moves at 6 and 15 mm/s)";
    EXPECT_LT(r.end_displayed_N, 0.1) << scheme << ": out of the phantom at the end, at rest";
    EXPECT_TRUE(fs::exists(o.config.out / "needle_force_depth.png"));
    fs::remove_all(o.config.out);
  }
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

TEST(NeedleSession, TheStylusFeelsATorqueWhenTheInsertedNeedleIsPushedSidewaysOrTwisted) {
  // on the emulated 5-DOF stylus, through its wrench mapping to the two Falcons
  for (int twist = 0; twist < 2; ++twist) {
    SessionOptions so;
    so.clock = "simulated";
    so.request_realtime = false;
    so.config.out = temp("session");
    so.duration = std::chrono::seconds(11);
    so.keep_every = 1;
    so.script_for = [twist](scenes::Scene& scene) -> devices::PoseTrajectory {
      auto& needle = dynamic_cast<scenes::NeedleScene&>(scene);
      auto t0 = std::make_shared<double>(-1.0);
      return [&needle, t0, twist](double t) {
        if (!needle.homed()) return devices::HandPose();
        if (*t0 < 0) *t0 = t;
        const double u = t - *t0;
        // down 35 mm at 6 mm/s, hold, then from 8 s the push or the twist
        Vec3 tip = needle.needle_home_m() - Vec3(0, 0, std::min(0.035, 0.006 * std::max(0.0, u - 0.5)));
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        if (u > 8.0 && !twist) tip.y() += std::min(0.003, 0.006 * (u - 8.0));
        if (u > 8.0 && twist) q = Eigen::Quaterniond(Eigen::AngleAxisd(std::min(0.06, 0.1 * (u - 8.0)), Vec3::UnitX()));
        return devices::HandPose(needle.hand_for_target(tip), q);
      };
    };
    Session session(so);
    std::string error;
    ASSERT_TRUE(session.open("needle", "emulated-dual-falcon", error)) << error;
    ASSERT_TRUE(session.run_to_end(error)) << error;
    const auto& rows = session.kept();
    ASSERT_GT(rows.size(), 10000u);
    // what the device renders is the scene's torque and its workspace
    // constraint's (39 mm down, a grip 10 mm forward meets its sphere): the
    // scene's is the rendered torque less the constraint's, from the same positions
    const engine::StylusSphericalConstraint constraint(devices::seed_dual_falcon_geometry(),
                                                       engine::SphericalConstraint{});
    auto scene_torque_x = [&](const engine::HapticSnapshot& s) {
      devices::DeviceSample at;
      at.falcon_position_m = s.falcon_position_m;
      return s.torque_Nm.x() - constraint.wrench(at).torque_Nm.x();
    };
    double before = 0, after = 0, depth = 0;
    int n_before = 0, n_after = 0;
    for (const engine::HapticSnapshot& s : rows) {
      if (s.t_s > 7.0 && s.t_s < 8.0) {
        before += scene_torque_x(s);
        ++n_before;
        depth = std::max(depth, s.scene_value);
      }
      if (s.t_s > 10.0) {
        after += scene_torque_x(s);
        ++n_after;
      }
      EXPECT_EQ(s.faults & engine::kFaultSlave, 0u);
    }
    before /= std::max(1, n_before);
    after /= std::max(1, n_after);
    EXPECT_GT(depth, 0.015) << "the needle is in the wax";
    // rendered by the stylus (the snapshot's torque is what the device put out)
    if (twist) EXPECT_LT(after - before, -1e-3) << "twisted about +x: the hand is turned back";
    else EXPECT_GT(after - before, 1e-3) << "pushed +y: the shaft's resistance above the tip turns the stylus about +x";
    fs::remove_all(so.config.out);
  }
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

TEST(SceneConfig, TheShippedNeedleFileIsTheDefaultsAndABadOneChangesNothing) {
  scenes::NeedleConfig c;
  ASSERT_TRUE(load_needle(FALCONRY_SOURCE_DIR "/assets/scenes/needle.toml", c));
  const scenes::NeedleConfig d;
  EXPECT_EQ(c.tissue.layers[0].puncture_N, d.tissue.layers[0].puncture_N) << "the file documents the defaults";
  EXPECT_EQ(c.tissue.layers[1].stick_band_m_s, d.tissue.layers[1].stick_band_m_s);
  EXPECT_EQ(c.tissue.surface_z_m, d.tissue.surface_z_m);
  EXPECT_EQ(c.admittance.stiffness.force, 160.0) << "Table 1";
  EXPECT_EQ(c.coupling.damping.moment, 1.2) << "Table 1";
  EXPECT_EQ(c.scheme, scenes::TeleoperationScheme::kUncoupled);
  const fs::path p = temp("needle.toml");
  auto refused = [&](const std::string& text, const std::string& expect) {
    std::ofstream(p) << text;
    scenes::NeedleConfig keep;
    const Status s = load_needle(p, keep);
    EXPECT_FALSE(s) << text;
    EXPECT_NE(s.message().find(expect), std::string::npos) << s.message();
    EXPECT_EQ(keep.tissue.layers[0].puncture_N, d.tissue.layers[0].puncture_N);
  };
  refused("[skin]\npuncture_N = 50.0\n", "skin.puncture_N");
  refused("[skin]\npunture_N = 2.0\n", "punture_N");
  refused("[admittance]\nstiffness = [160.0]\n", "array of 2 numbers");
  refused("[teleoperation]\nscheme = \"both\"\n", "teleoperation.scheme");
  refused("[phantom]\ncentre_x_m = 0.6\nsurface_z_m = 0.05\n", "cannot reach the needle's home");
  refused("[phantom]\ncentre_x_m = 0.385\nsurface_z_m = 0.05\n", "cannot reach the phantom's bottom");
  refused("[phantom]\nsurface_z_m = 0.03\n", "thicker than its top is high");
  fs::remove(p);
}

}  // namespace
}  // namespace falconry::app
