// Sessions and rigs on emulated devices and the simulated clock: gains
// published by the UI side reach the haptic thread, the mouse's target moves
// every kind of device, switching devices leaves the old one at zero force,
// presets round-trip and refuse bad files, and headless runs write frames
// and data (and refuse bad input with exit code 2).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/experiment_command.hpp"
#include "app/headless_command.hpp"
#include "app/presets.hpp"
#include "app/scene_config.hpp"
#include "app/session.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "scenes/wall/wall_scene.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("falconry_session_" + name); }

SessionOptions simulated() {
  SessionOptions o;
  o.clock = "simulated";
  o.request_realtime = false;
  o.config.out = temp("out");
  return o;
}

// the newest snapshot once the loop has run `t_s` seconds
engine::HapticSnapshot run_until(Session& s, double t_s);

// the newest snapshot `seconds` of loop time from now (the simulated loop
// races ahead: a change made now is only seen from now on)
engine::HapticSnapshot run_for(Session& s, double seconds) {
  const engine::HapticSnapshot* now = s.latest();
  return run_until(s, (now ? now->t_s : 0.0) + seconds);
}

engine::HapticSnapshot run_until(Session& s, double t_s) {
  for (int i = 0; i < 20000; ++i) {
    if (const engine::HapticSnapshot* snap = s.latest(); snap && snap->t_s >= t_s) return *snap;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ADD_FAILURE() << "the loop did not reach t = " << t_s;
  return {};
}

TEST(Session, APublishedGainIsTakenByTheHapticThreadAtATickBoundary) {
  Session session(simulated());
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  const engine::HapticSnapshot before = run_until(session, 0.2);
  EXPECT_EQ(before.params[0], 2000.0) << "the seed stiffness";
  scenes::ParamValues v = session.published_params();
  v[0] = 1234.0;
  v[2] = 0.01;
  session.publish_params(v);
  const engine::HapticSnapshot after = run_until(session, before.t_s + 0.2);
  EXPECT_EQ(after.params[0], 1234.0);
  EXPECT_EQ(after.params[2], 0.01);
  EXPECT_GT(after.params_applied, before.params_applied);
  session.close();
  EXPECT_EQ(session.rig()->device().output().force_N, Vec3::Zero());
}

TEST(Session, TheMouseTargetMovesTheEmulatedFalcon) {
  Session session(simulated());
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  devices::OperatorHand* hand = session.rig()->hand();
  ASSERT_NE(hand, nullptr);
  EXPECT_TRUE(hand->in_control());
  hand->set_target(devices::HandPose(Vec3(0.01, 0.03, -0.02), Eigen::Quaterniond::Identity()));
  const engine::HapticSnapshot s = run_for(session, 1.5);
  EXPECT_NEAR(s.tool_position_m.y(), 0.03, 0.004);
  EXPECT_NEAR(s.tool_position_m.z(), -0.02, 0.006) << "a little sag under the grip's weight";
  EXPECT_NEAR(s.tool_position_m.x(), 0.01, 0.004);
}

TEST(Session, TheMouseRotatesTheStylusAndTheWrist) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  for (const char* device : {"emulated-dual-falcon", "emulated-falcon-wrist"}) {
    Session session(simulated());
    std::string error;
    ASSERT_TRUE(session.open("wall", device, error)) << error;
    ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << device << ": " << session.message();
    session.rig()->hand()->set_target(devices::HandPose(Vec3::Zero(), turn));
    const engine::HapticSnapshot s = run_for(session, 2.0);
    const Eigen::Quaterniond q(s.orientation_wxyz[0], s.orientation_wxyz[1], s.orientation_wxyz[2],
                               s.orientation_wxyz[3]);
    // the stylus has no roll, so compare where the turned axis points
    const Vec3 axis = std::string(device) == "emulated-dual-falcon" ? Vec3::UnitZ() : Vec3::UnitX();
    const double angle = std::acos(std::clamp((q * axis).dot(turn * axis), -1.0, 1.0));
    EXPECT_LT(angle, 0.06) << device << ": the device turned with the hand";
    EXPECT_GT(std::acos(std::clamp((q * axis).dot(axis), -1.0, 1.0)), 0.2) << device << ": and away from home";
    session.close();
  }
}

TEST(Session, SwitchingDevicesStopsTheOldOneAtZeroForce) {
  Session session(simulated());
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning);
  session.rig()->hand()->set_target(devices::HandPose(Vec3(-0.04, 0, 0), Eigen::Quaterniond::Identity()));  // into the wall
  const engine::HapticSnapshot pushing = run_for(session, 1.5);
  EXPECT_GT(pushing.force_N.x(), 1.0) << "the wall pushes back";
  // a wrong name changes nothing: the old device runs on
  EXPECT_FALSE(session.open("wall", "no-such-device", error));
  EXPECT_EQ(session.phase(), SessionPhase::kRunning);
  EXPECT_EQ(session.device_name(), "emulated");
  session.close();
  EXPECT_EQ(session.rig()->device().output().force_N, Vec3::Zero()) << "the old device stopped at zero";
  ASSERT_TRUE(session.open("wall", "emulated-falcon-wrist", error)) << error;
  EXPECT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  EXPECT_EQ(session.device_name(), "emulated-falcon-wrist");
  EXPECT_FALSE(session.open("wall", "no-such-device", error));
  EXPECT_NE(error.find("emulated-dual-falcon"), std::string::npos) << "the error lists the devices: " << error;
  EXPECT_FALSE(session.open("no-such-scene", "emulated", error));
  EXPECT_NE(error.find("wall"), std::string::npos) << error;
}

TEST(Session, TheBallAndBeamOnTheRealClockStopsCleanly) {
  // the rig's hand calls into the scene: the rig must go before the scene
  SessionOptions o = simulated();
  o.clock = "real";
  o.script_for = scripted_player;
  auto session = std::make_unique<Session>(o);
  std::string error;
  ASSERT_TRUE(session->open("ball-beam", "emulated", error)) << error;
  std::string recording_error;
  EXPECT_FALSE(session->start_recording(temp("too_early.csv"), recording_error)) << "not before it runs";
  ASSERT_EQ(session->wait_started(), SessionPhase::kRunning) << session->message();
  run_for(*session, 0.3);
  ASSERT_TRUE(session->open("wall", "emulated", error)) << "switching scenes on the same device: " << error;
  ASSERT_EQ(session->wait_started(), SessionPhase::kRunning) << session->message();
  session.reset();  // and destroyed while running
}

TEST(Session, RecordingWhileRunningWritesEveryTickBetweenStartAndStop) {
  Session session(simulated());
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning);
  run_until(session, 0.1);
  const fs::path csv = temp("recording.csv");
  ASSERT_TRUE(session.start_recording(csv, error)) << error;
  const double t0 = run_until(session, 0.0).t_s;
  run_until(session, t0 + 0.5);
  session.stop_recording();
  std::ifstream f(csv);
  std::string line;
  std::vector<double> ticks;
  std::getline(f, line);  // header: t_s first
  EXPECT_EQ(line.rfind("t_s,", 0), 0u) << line;
  while (std::getline(f, line)) ticks.push_back(std::stod(line.substr(0, line.find(','))));
  ASSERT_GT(ticks.size(), 400u);
  for (std::size_t i = 1; i < ticks.size(); ++i) ASSERT_NEAR(ticks[i] - ticks[i - 1], 0.001, 1e-6) << "no tick lost at " << i;
  fs::remove(csv);
}

TEST(Presets, RoundTripAndRefuseBadFilesWithoutChangingAnything) {
  scenes::WallScene wall;
  scenes::ParamValues v = scenes::seed_values(wall);
  v[0] = 1500.0;
  engine::ForceLimits l;
  l.max_force_N = 5.0;
  const fs::path p = temp("preset.toml");
  ASSERT_TRUE(save_preset(p, wall, v, l));
  scenes::ParamValues back = scenes::seed_values(wall);
  engine::ForceLimits lback;
  ASSERT_TRUE(load_preset(p, wall, back, lback));
  EXPECT_EQ(back[0], 1500.0);
  EXPECT_EQ(lback.max_force_N, 5.0);

  auto bad = [&](const std::string& text, const std::string& expect) {
    std::ofstream(p) << text;
    scenes::ParamValues keep = scenes::seed_values(wall);
    engine::ForceLimits keep_l;
    const Status s = load_preset(p, wall, keep, keep_l);
    EXPECT_FALSE(s) << text;
    EXPECT_NE(s.message().find(expect), std::string::npos) << s.message();
    EXPECT_EQ(keep[0], 2000.0) << "nothing changed";
    EXPECT_EQ(keep_l.max_force_N, engine::ForceLimits{}.max_force_N);
  };
  bad("scene = \"wall\"\n[wall]\nstiffness_N_m = 99999.0\n", "stiffness_N_m");
  bad("scene = \"wall\"\n[wall]\nstifness_N_m = 100.0\n", "stifness_N_m");
  bad("scene = \"ball-beam\"\n", "ball-beam");
  bad("scene = \"wall\"\n[limits]\nmax_force_N = 100.0\n", "max_force_N");
  bad("scene = \"wall\"\n[wall\n", "preset");
  fs::remove(p);
}

TEST(Headless, WritesFramesWithTheSceneAndThePanelAndTheRunsCsv) {
  HeadlessOptions o;
  o.config.out = temp("headless");
  fs::remove_all(o.config.out);
  o.device = "emulated";
  o.frames = 6;
  std::ostringstream out, err;
  ASSERT_EQ(run_headless(o, out, err), 0) << err.str();
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    EXPECT_TRUE(fs::exists(o.config.out / name)) << name;
  }
  std::ifstream csv(o.config.out / "wall_run.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_NEAR(rows, 200, 2) << "6 frames at 30 frames/s: 0.2 s of 1 kHz ticks";
  EXPECT_NE(out.str().find("OpenGL"), std::string::npos);
  fs::remove_all(o.config.out);
}

TEST(Headless, BadInputIsExitCodeTwoWithAReason) {
  HeadlessOptions o;
  o.config.out = temp("headless_bad");
  std::ostringstream out, err;
  o.frames = 0;
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_NE(err.str().find("--frames"), std::string::npos);
  o.frames = 3;
  o.device = "falcon-typo";
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_NE(err.str().find("the devices are"), std::string::npos);
  o.device = "falcon";  // a real Falcon needs Novint's firmware file
  o.config.firmware = "/nonexistent/falcon_firmware.bin";
  EXPECT_EQ(run_headless(o, out, err), 2);
  EXPECT_NE(err.str().find("falcon_firmware.bin"), std::string::npos) << err.str();
  fs::remove_all(o.config.out);
}

}  // namespace
}  // namespace falconry::app

namespace falconry::app {
namespace {

struct BallBeamRun {
  int rows = 0;
  double falls = -1;
  double max_off_centre_m = 0;
};

BallBeamRun read_ball_beam_csv(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  BallBeamRun r;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ++r.rows;
    r.falls = v.back();
    r.max_off_centre_m = std::max(r.max_off_centre_m, std::hypot(v[4], v[5]));
  }
  return r;
}

TEST(BallBeamExperiment, TheScriptedOperatorKeepsTheBallOnThePlateFor20Seconds) {
  for (const char* device : {"emulated-falcon-wrist", "emulated-dual-falcon"}) {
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
    EXPECT_LT(r.max_off_centre_m, 0.15) << device << ": and stayed well inside the 20 cm half-plate";
    EXPECT_TRUE(fs::exists(o.config.out / "ball_beam_torques.png"));
    fs::remove_all(o.config.out);
  }
}

TEST(BallBeamExperiment, InAnalyticModeJoint4GetsNoTorqueWhileJoints5And6Do) {
  SessionOptions so = simulated();
  so.keep_every = 1;
  so.duration = std::chrono::seconds(6);
  so.script_for = scripted_player;
  Session session(so);
  std::string error;
  ASSERT_TRUE(session.open("ball-beam", "emulated-falcon-wrist", error)) << error;
  scenes::ParamValues v = session.published_params();
  v[4] = 1.0;  // eq. (21)
  session.publish_params(v);
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  while (session.running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  session.close();
  double max4 = 0, max5 = 0, max6 = 0;
  int analytic = 0;
  for (const engine::HapticSnapshot& s : session.kept()) {
    if (s.params[4] != 1.0) continue;
    ++analytic;
    max4 = std::max(max4, std::abs(s.joint_torque_Nm[3]));
    max5 = std::max(max5, std::abs(s.joint_torque_Nm[4]));
    max6 = std::max(max6, std::abs(s.joint_torque_Nm[5]));
  }
  EXPECT_GT(analytic, 5000);
  EXPECT_LT(max4, 1e-12) << "no vertical torque, and joint 4's axis is vertical (zero to rounding)";
  EXPECT_GT(max5, 5e-4) << "the first ball starts on the x axis: joint 5 sees less, but not nothing";
  EXPECT_GT(max6, 2e-3);
}

TEST(BallBeamExperiment, BadInputIsExitCodeTwo) {
  ExperimentOptions o;
  o.config.out = temp("ball_beam_bad");
  std::ostringstream out, err;
  o.device = "falcon-wrist";  // a real device cannot be held by a script
  EXPECT_EQ(run_experiment(o, out, err), 2);
  EXPECT_NE(err.str().find("--operator human"), std::string::npos) << err.str();
  o.device = "emulated-falcon-wrist";
  o.duration_s = -1;
  EXPECT_EQ(run_experiment(o, out, err), 2);
  fs::remove_all(o.config.out);
}

}  // namespace
}  // namespace falconry::app

namespace falconry::app {
namespace {

TEST(SceneConfig, TheShippedBallBeamFileLoadsAndABadOneChangesNothing) {
  scenes::BallBeamConfig c;
  ASSERT_TRUE(load_ball_beam(FALCONRY_SOURCE_DIR "/assets/scenes/ball_beam.toml", c));
  const scenes::BallBeamConfig defaults;
  EXPECT_EQ(c.ball_radius_m, defaults.ball_radius_m) << "the file documents the defaults";
  EXPECT_EQ(c.rotation_k, defaults.rotation_k);
  const fs::path p = temp("ball_beam.toml");
  auto refused = [&](const std::string& text, const std::string& expect) {
    std::ofstream(p) << text;
    scenes::BallBeamConfig keep;
    const Status s = load_ball_beam(p, keep);
    EXPECT_FALSE(s) << text;
    EXPECT_NE(s.message().find(expect), std::string::npos) << s.message();
    EXPECT_EQ(keep.ball_mass_kg, defaults.ball_mass_kg);
  };
  refused("[ball]\nmass_kg = 50.0\n", "ball.mass_kg");
  refused("[ball]\nmas_kg = 0.2\n", "mas_kg");
  refused("[feel]\nmode = \"sideways\"\n", "feel.mode");
  refused("[plate]\nheight_m = 0.3\nhalf_size_m = 0.9\nmax_tilt_rad = 1.0\n", "too low");
  fs::remove(p);
}

}  // namespace
}  // namespace falconry::app
