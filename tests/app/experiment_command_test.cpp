// `falconry experiment ball-beam`: the scripted operator keeps the ball on
// the plate, the analytic mode leaves wrist joint 4 without torque, and bad
// input is exit code 2.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <cmath>
#include <vector>

#include "app/experiment_command.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;
using testing::run_for;
using testing::run_until;
using testing::simulated;
using testing::temp;

struct BallBeamRun {
  int rows = 0;
  double falls = -1;
  double balance_s = 0;
  double max_off_centre_m = 0;
  // the ball's torque on the plate about x and y, rms over each whole 5 s window
  std::vector<std::array<double, 2>> window_rms_Nm;
};

BallBeamRun read_ball_beam_csv(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  BallBeamRun r;
  std::vector<std::array<double, 3>> sums;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ++r.rows;
    r.falls = v.back();
    r.balance_s = v[v.size() - 2];
    r.max_off_centre_m = std::max(r.max_off_centre_m, std::hypot(v[4], v[5]));
    const auto window = static_cast<std::size_t>(v[0] / 5.0);
    if (window >= sums.size()) sums.resize(window + 1, {0.0, 0.0, 0.0});
    sums[window][0] += v[6] * v[6];
    sums[window][1] += v[7] * v[7];
    sums[window][2] += 1.0;
  }
  for (const auto& w : sums)
    if (w[2] > 4000) r.window_rms_Nm.push_back({std::sqrt(w[0] / w[2]), std::sqrt(w[1] / w[2])});
  return r;
}

TEST(BallBeamExperiment, TheScriptedOperatorSteersTheBallRoundThePlateFor20Seconds) {
  for (const char* device : {"emulated-falcon-wrist", "emulated-dual-falcon", "emulated"}) {
    ExperimentOptions o;
    o.config.out = temp(std::string("ball_beam_") + device);
    fs::remove_all(o.config.out);
    o.device = device;
    o.duration_s = 20.0;
    std::ostringstream out, err;
    ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
    const BallBeamRun r = read_ball_beam_csv(o.config.out / "ball_beam.csv");
    EXPECT_NEAR(r.rows, 20000, 2) << device;
    EXPECT_EQ(r.falls, 0.0) << device << ": the ball never fell\n" << out.str();
    EXPECT_GT(r.balance_s, 18.0) << device << ": the first ball dropped within 2 s";
    EXPECT_LT(r.max_off_centre_m, 0.15) << device << ": and stayed well inside the 20 cm half-plate";
    // seed 001's operator keeps the ball moving: both axes carry torque in
    // every 5 s window after the first (a 7 cm circle gives about 50 mN m rms)
    ASSERT_EQ(r.window_rms_Nm.size(), 4u);
    for (std::size_t w = 1; w < r.window_rms_Nm.size(); ++w)
      for (int axis = 0; axis < 2; ++axis)
        EXPECT_GT(r.window_rms_Nm[w][static_cast<std::size_t>(axis)], 0.02)
            << device << ": window " << w << ", about " << "xy"[axis];
    EXPECT_TRUE(fs::exists(o.config.out / "ball_beam_torques.png"));
    EXPECT_FALSE(fs::exists(o.config.out / "session.csv")) << "only with --session-csv";
    fs::remove_all(o.config.out);
  }
}

TEST(BallBeamExperiment, AStillHandKeepsTheBallOnTheLevelPlateForAMinute) {
  for (const char* device : {"emulated-falcon-wrist", "emulated-dual-falcon", "emulated"}) {
    ExperimentOptions o;
    o.config.out = temp(std::string("ball_beam_still_") + device);
    fs::remove_all(o.config.out);
    o.device = device;
    o.operator_kind = "still";
    o.duration_s = 60.0;
    std::ostringstream out, err;
    ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
    const BallBeamRun r = read_ball_beam_csv(o.config.out / "ball_beam.csv");
    EXPECT_EQ(r.falls, 0.0) << device << "\n" << out.str();
    EXPECT_GT(r.balance_s, 58.0) << device << ": the ball dropped on the level plate within 2 s";
    EXPECT_LT(r.max_off_centre_m, 0.01) << device << ": and stayed near the centre where it dropped";
    fs::remove_all(o.config.out);
  }
}

TEST(BallBeamExperiment, SessionCsvIsWrittenWhenAskedForWithEveryTick) {
  ExperimentOptions o;
  o.config.out = temp("ball_beam_session_csv");
  fs::remove_all(o.config.out);
  o.duration_s = 2.0;
  o.session_csv = true;
  std::ostringstream out, err;
  ASSERT_EQ(run_experiment(o, out, err), 0) << err.str();
  std::ifstream f(o.config.out / "session.csv");
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("t_s,", 0), 0u);
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 2000);
  fs::remove_all(o.config.out);
}

TEST(BallBeamExperiment, InAnalyticModeJoint4GetsNoTorqueWhileJoints5And6Do) {
  SessionOptions so = simulated();
  so.keep_every = 1;
  so.duration = std::chrono::seconds(6);
  so.scripted = true;
  Session session(so);
  std::string error;
  ASSERT_TRUE(session.open("ball-beam", "emulated-falcon-wrist", error)) << error;
  const auto& params = session.scene()->params();
  const std::size_t mode = static_cast<std::size_t>(
      std::find_if(params.begin(), params.end(), [](const ParamSpec& p) { return p.key == "feel.mode"; }) -
      params.begin());
  ASSERT_LT(mode, params.size());
  scenes::ParamValues v = session.published_params();
  v[mode] = 1.0;  // analytic: eq. (21)
  session.publish_params(v);
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  while (session.running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  session.close();
  double max4 = 0, max5 = 0, max6 = 0;
  int analytic = 0;
  for (const engine::HapticSnapshot& s : session.kept()) {
    if (s.params[mode] != 1.0) continue;
    ++analytic;
    max4 = std::max(max4, std::abs(s.joint_torque_Nm[3]));
    max5 = std::max(max5, std::abs(s.joint_torque_Nm[4]));
    max6 = std::max(max6, std::abs(s.joint_torque_Nm[5]));
  }
  EXPECT_GT(analytic, 5000);
  EXPECT_LT(max4, 1e-12) << "no vertical torque, and joint 4's axis is vertical (zero to rounding)";
  EXPECT_GT(max5, 0.02) << "the ball goes round the plate: both joints carry its torque";
  EXPECT_GT(max6, 0.02);
}

TEST(BallBeamExperiment, BadInputIsExitCodeTwo) {
  ExperimentOptions o;
  o.config.out = temp("ball_beam_bad");
  std::ostringstream out, err;
  o.device = "falcon-wrist";  // a real device cannot be held by a script
  EXPECT_EQ(run_experiment(o, out, err), 2);
  EXPECT_NE(err.str().find("--operator human"), std::string::npos) << err.str();
  o.device = "emulated-falcon-wrist";
  o.operator_kind = "human";  // nobody would hold it
  EXPECT_EQ(run_experiment(o, out, err), 2);
  EXPECT_NE(err.str().find("nobody holds an emulated device"), std::string::npos) << err.str();
  o.operator_kind = "still";
  o.duration_s = -1;
  EXPECT_EQ(run_experiment(o, out, err), 2);
  fs::remove_all(o.config.out);
}

}  // namespace
}  // namespace falconry::app
