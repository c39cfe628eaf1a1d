// Sessions and rigs on emulated devices and the simulated clock: gains
// published by the UI side reach the haptic thread, the mouse's target moves
// every kind of device, switching devices leaves the old one at zero force,
// a session stopped or destroyed while running joins its loop with the
// device at zero, and the stylus renders an inserted needle's torque.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/stat.h>

#include "app/session.hpp"
#include "scenes/registry.hpp"
#include "scenes/wall/wall_scene.hpp"
#include "engine/virtual_fixture.hpp"
#include "scenes/needle/needle.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

namespace fs = std::filesystem;
using testing::run_for;
using testing::run_until;
using testing::simulated;
using testing::temp;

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

// a tuning session's "count from now": after a buzz the observer's count
// (less what the wall holds) is well below zero; from the next tick it
// starts again at zero, and the snapshot says so
TEST(Session, TheEnergyCountStartsAgainWhenAsked) {
  SessionOptions o = simulated();
  o.hand = devices::firm_hand();
  Session session(o);
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  scenes::ParamValues v = session.published_params();
  v[scenes::kWallStiffness] = 12000.0;  // at the top of its range, without damping: it buzzes
  v[scenes::kWallDamping] = 0.0;
  session.publish_params(v);
  session.rig()->hand()->set_target(devices::HandPose(Vec3(-0.029, 0, 0), Eigen::Quaterniond::Identity()));
  const engine::HapticSnapshot buzzing = run_for(session, 3.0);
  ASSERT_LT(engine::dissipated_energy_J(buzzing), -0.5e-3) << "the buzz generated energy";
  session.restart_energy_count();
  const engine::HapticSnapshot after = run_for(session, 0.05);
  EXPECT_GT(after.stored_energy_J, 0.0) << "still in the wall";
  // (the buzz goes on, and keeps generating a little from the restart on)
  EXPECT_GT(engine::dissipated_energy_J(after), 0.25 * engine::dissipated_energy_J(buzzing)) << "the deficit forgotten";
  EXPECT_LT(std::abs(engine::dissipated_energy_J(after)), 0.5e-3) << "counted from the restart";
  EXPECT_GT(after.energy_J, 0.0) << "the count starts at what the wall holds, not at 0";
}

TEST(Session, TheMouseRotatesTheStylusAndTheWrist) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  for (const char* device : {"emulated-dual-falcon", "emulated-falcon-wrist"}) {
    Session session(simulated());
    std::string error;
    ASSERT_TRUE(session.open("wall", device, error)) << error;
    ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << device << ": " << session.message();
    // the panel's status has a line for the wrist controller, and only where there is one
    if (std::string(device) == "emulated-falcon-wrist")
      EXPECT_NE(session.rig()->wrist_status().find("wrist controller: answering"), std::string::npos)
          << session.rig()->wrist_status();
    else
      EXPECT_TRUE(session.rig()->wrist_status().empty());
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

// the mouse's aim pulled toward the user past the stylus' sphere is kept
// inside it: held there, the firm hand no longer holds the stylus against the
// sphere with its couple cut at the torque limit (15 206 of 17 143 ticks)
TEST(Session, TheMousesAimStaysInsideTheStylusSphere) {
  SessionOptions so = simulated();
  so.hand = devices::firm_hand();
  Session session(so);
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated-dual-falcon", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
  devices::HandPose aim(Vec3(0.03, 0.03, 0.02), Eigen::Quaterniond::Identity());  // 30 mm toward the user
  session.rig()->keep_in_reach(aim);
  EXPECT_LT(aim.position_m.x(), 0.03) << "moved back";
  session.rig()->hand()->set_target(aim);
  const engine::HapticSnapshot s = run_for(session, 3.0);
  session.close();
  EXPECT_EQ(s.faults & engine::kFaultLimited, 0u) << "resting at the aim, nothing is cut";
  EXPECT_LT(s.force_N.norm(), 0.5) << "the sphere barely touched";
  // a single Falcon has no sphere: its aim is its own
  Session one(so);
  ASSERT_TRUE(one.open("wall", "emulated", error)) << error;
  ASSERT_EQ(one.wait_started(), SessionPhase::kRunning);
  devices::HandPose free(Vec3(0.03, 0.03, 0.02), Eigen::Quaterniond::Identity());
  one.rig()->keep_in_reach(free);
  EXPECT_EQ(free.position_m, Vec3(0.03, 0.03, 0.02));
  one.close();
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
  o.scripted = true;
  auto session = std::make_unique<Session>(o);
  std::string error;
  ASSERT_TRUE(session->open("ball-beam", "emulated", error)) << error;
  std::string recording_error;
  EXPECT_FALSE(session->start_recording(temp("too_early.csv"), recording_error)) << "not before it runs";
  ASSERT_EQ(session->wait_started(), SessionPhase::kRunning) << session->message();
  run_for(*session, 0.3);
  EXPECT_EQ(session->ended_reports(), "");
  ASSERT_TRUE(session->open("wall", "emulated", error)) << "switching scenes on the same device: " << error;
  ASSERT_EQ(session->wait_started(), SessionPhase::kRunning) << session->message();
  // the switched-from run's report is kept for the exit, not dropped
  const std::string& ended = session->ended_reports();
  EXPECT_EQ(ended.rfind("the ball-beam on emulated, before the switch:\n", 0), 0u) << ended;
  EXPECT_NE(ended.find("\nloop: "), std::string::npos) << ended;
  EXPECT_NE(ended.find("\nsafety: "), std::string::npos) << ended;
  run_for(*session, 0.3);
  session->close();
  EXPECT_FALSE(session->running()) << "the loop's thread has joined";
  EXPECT_EQ(session->phase(), SessionPhase::kStopped);
  EXPECT_EQ(session->rig()->device().output().force_N, Vec3::Zero()) << "the device ended at zero force";
  // and one destroyed while running stops the same way (nothing hangs, nothing is left running)
  ASSERT_TRUE(session->open("ball-beam", "emulated-falcon-wrist", error)) << error;
  ASSERT_EQ(session->wait_started(), SessionPhase::kRunning) << session->message();
  run_for(*session, 0.2);
  session.reset();
}

TEST(Session, RecordingWhileRunningWritesEveryTickBetweenStartAndStop) {
  Session session(simulated());
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  ASSERT_EQ(session.wait_started(), SessionPhase::kRunning);
  run_until(session, 0.1);
  // in a folder that does not exist yet (the window's default is <out>/recording.csv)
  const fs::path folder = temp("recording_folder");
  fs::remove_all(folder);
  const fs::path csv = folder / "recording.csv";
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
  fs::remove_all(folder);
  // a folder that cannot be made is refused with its reason, and nothing records
  EXPECT_FALSE(session.start_recording("/proc/self/fd/x/recording.csv", error));
  EXPECT_NE(error.find("/proc/self/fd/x"), std::string::npos) << error;
  EXPECT_FALSE(session.recording());
}

// the tick column of a recording, checked consecutive from 0; its row count
std::size_t consecutive_ticks(std::istream& in) {
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,tick");
  std::size_t n = 0;
  while (std::getline(in, line)) {
    const auto tick = std::stoull(line.substr(line.find(',') + 1));
    if (tick != n) {
      ADD_FAILURE() << "row " << n << " holds tick " << tick << ": a row lost";
      return n;
    }
    ++n;
  }
  return n;
}

// Under the simulated clock the loop waits for the recorder: a disk slower
// than the loop (a pipe nobody reads for half a second) loses no row.
TEST(Session, UnderTheSimulatedClockASlowDiskLosesNoRow) {
  const fs::path fifo = temp("slow_disk.csv");
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::size_t rows = 0;
  std::thread reader([&] {
    std::ifstream in(fifo);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the loop runs far ahead of a reader
    rows = consecutive_ticks(in);
  });
  SessionOptions o = simulated();
  o.scripted = true;
  o.duration = std::chrono::seconds(60);  // 60 000 rows: the ring holds 32 768
  o.record_csv = fifo;
  o.record_fields = {"t_s", "tick"};
  Session session(o);
  std::string error;
  ASSERT_TRUE(session.open("wall", "emulated", error)) << error;
  EXPECT_TRUE(session.run_to_end(error)) << error;
  reader.join();
  EXPECT_EQ(rows, 60000u);
  EXPECT_EQ(session.run_rows(), 60000u);
  fs::remove(fifo);
}

// 300 s of every scene, simulated: every tick on disk
TEST(Session, FiveSimulatedMinutesOfEverySceneKeepEveryTick) {
  for (const scenes::SceneKind& kind : scenes::scene_kinds()) {
    SessionOptions o = simulated();
    o.scripted = true;
    o.duration = std::chrono::seconds(300);
    o.record_csv = temp(kind.name + "_300s.csv");
    o.record_fields = {"t_s", "tick"};
    Session session(o);
    std::string error;
    ASSERT_TRUE(session.open(kind.name, "emulated", error)) << error;
    ASSERT_TRUE(session.run_to_end(error)) << kind.name << ": " << error;
    std::ifstream in(o.record_csv);
    EXPECT_EQ(consecutive_ticks(in), 300000u) << kind.name;
    EXPECT_EQ(session.run_rows(), 300000u) << kind.name;
    fs::remove(o.record_csv);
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
      auto& needle = static_cast<scenes::NeedleScene&>(scene);  // the session opened the needle scene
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
        depth = std::max(depth, engine::read_view_member(s, &scenes::NeedleView::depth_m));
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

}  // namespace
}  // namespace falconry::app
