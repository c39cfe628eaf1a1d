// The ball and beam played as a person plays it with the window's mouse: a
// player who looks 60 times a second, sees the screen as it was 200 ms ago
// (a human's reaction time), and moves the mouse only in whole pixels, each
// move a pixel or so off where it was meant to land, through
// the window's own drag (app::left_drag) at the scene's resolution. It must
// keep the ball on the plate for 30 s on every emulated device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <random>

#include "app/mouse_drag.hpp"
#include "core/rotation.hpp"
#include "scenes/ball_beam/ball_beam.hpp"
#include "tests/support/session.hpp"

namespace falconry::app {
namespace {

using Eigen::Quaterniond;

struct Seen {
  double t_s;
  Vec3 ball_m, ball_m_s;
  Vec3 plate_tilt;  // rotation vector
};

// The person: an outer loop on the ball as seen (a PD law gives the plate tilt
// that rolls it to where they want it: to a place 5 cm out, held there for
// 10 s, then the next of three, so the ball is never simply left at rest
// where it dropped, and holding it still off the centre takes the plate
// trimmed level to a fraction of a degree), an inner loop on the plate as seen (the
// plate gives under the torque the hand feels: push the mouse further by the
// integral of that error, as anyone watching a tray sag does). Gains chosen
// for the 200 ms delay: about 2 s to bring the ball back.
struct MousePlayer {
  scenes::BallBeamScene* scene = nullptr;
  scenes::MouseMapping mapping;
  ViewAxes view;
  bool tool_turns = false;
  devices::HandPose target;   // the window's target, moved only by drags
  double cursor_x = 0.0, cursor_y = 0.0;  // where the drags have taken the mouse, in pixels
  Vec3 correction = Vec3::Zero();
  double next_frame_s = 0.0, last_t_s = -1.0;
  std::deque<Seen> seen;
  std::mt19937 random{7};
  std::normal_distribution<double> jitter{0.0, kJitter_px};
  long pixels_moved = 0;
  double error_sum_m = 0.0;  // the ball's distance from where the player wants it, over frames
  int frames = 0;

  static constexpr double kFrame_s = 1.0 / 60.0, kDelay_s = 0.2;
  static constexpr double kKp = 2.0, kKd = 2.2, kKi = 2.0, kMaxTilt_rad = 0.15;
  static constexpr int kMaxPixelsPerFrame = 40;
  static constexpr double kJitter_px = 1.0;
  static constexpr double kGoalRadius_m = 0.05, kHold_s = 10.0;

  devices::HandPose operator()(double t) {
    if (t <= last_t_s) return target;  // the stylus' two grips ask at one time
    last_t_s = t;
    seen.push_back({t, scene->ball_on_plate_m(), scene->ball_velocity_m_s(),
                    rotation_log(scenes::swing_of(scene->plate_orientation()))});
    if (t < next_frame_s) return target;
    next_frame_s = t + kFrame_s;
    while (seen.size() > 1 && seen[1].t_s <= t - kDelay_s) seen.pop_front();
    const Seen& s = seen.front();
    if (scene->ball_waiting()) {
      // level the plate to get a ball (it drops once level for 0.3 s)
      correction += -0.5 * kFrame_s * s.plate_tilt;
    }
    const double roll = 5.0 / 7.0 * 9.81;
    // where the player wants the ball: three places 5 cm out, 10 s each
    const double since = std::max(0.0, scene->round_s());
    const int hold = static_cast<int>(since / kHold_s) % 3;
    const Vec3 goal = kGoalRadius_m * Vec3(std::cos(2.1 * hold), std::sin(2.1 * hold), 0.0);
    if (!scene->ball_waiting() && std::fmod(since, kHold_s) > 0.5 * kHold_s) {
      error_sum_m += (scene->ball_on_plate_m() - goal).head<2>().norm();
      ++frames;
    }
    const Vec3 a = -kKp * (s.ball_m - goal) - kKd * s.ball_m_s;
    const Vec3 wanted(std::clamp(-a.y() / roll, -kMaxTilt_rad, kMaxTilt_rad),
                      std::clamp(a.x() / roll, -kMaxTilt_rad, kMaxTilt_rad), 0.0);
    if (!scene->ball_waiting()) correction += kKi * kFrame_s * (wanted - s.plate_tilt);
    correction = correction.cwiseMax(-0.3).cwiseMin(0.3);
    const Vec3 aim = scene->ball_waiting() ? correction : Vec3(wanted + correction);
    // the drag's tilt per floor pixel: (-d.y, d.x) times the scene's angle a pixel
    const double rad_per_px = tool_turns ? mapping.rad_per_px : mapping.metres_per_px / scene->config().lever_m;
    const Vec3 d(aim.y() / rad_per_px, -aim.x() / rad_per_px, 0.0);  // floor pixels
    const Vec3 right = Vec3(view.right.x(), view.right.y(), 0.0).normalized(),
               away = Vec3(-view.back.x(), -view.back.y(), 0.0).normalized();
    const double want_x = d.dot(right), want_y = -d.dot(away);
    // a hand on a mouse is not exact: each move lands a pixel or so off (motor noise)
    const double dx = std::clamp(std::round(want_x - cursor_x + jitter(random)), -1.0 * kMaxPixelsPerFrame,
                                 1.0 * kMaxPixelsPerFrame);
    const double dy = std::clamp(std::round(want_y - cursor_y + jitter(random)), -1.0 * kMaxPixelsPerFrame,
                                 1.0 * kMaxPixelsPerFrame);
    cursor_x += dx;
    cursor_y += dy;
    pixels_moved += static_cast<long>(std::abs(dx) + std::abs(dy));
    left_drag(target, mapping, 1.0, tool_turns, view, dx, dy);
    return target;
  }
};

TEST(MousePlayer, KeepsTheBallOnThePlateFor30SecondsMovingInWholePixelsWithA200msDelay) {
  for (const char* device : {"emulated-falcon-wrist", "emulated-dual-falcon", "emulated"}) {
    SessionOptions so = testing::simulated();
    so.keep_every = 1;
    // the ball drops once the plate has been level 0.3 s after the hand takes
    // over from the homing strokes (2.2 s in, on one Falcon): 30 s of play after it
    so.duration = std::chrono::seconds(33);
    so.hand = devices::firm_hand();  // the window's mouse hand
    auto player = std::make_shared<MousePlayer>();
    // set before the session starts: the player runs on the haptic thread from then on
    player->tool_turns = std::string(device) != "emulated";
    so.script_for = [player](scenes::Scene& scene) {
      auto& bb = static_cast<scenes::BallBeamScene&>(scene);
      player->scene = &bb;
      player->mapping = bb.mouse(bb.values());
      engine::OrbitCamera camera;
      bb.home_camera(camera);
      const engine::Mat4f v = camera.view();
      player->view = ViewAxes{v.block<1, 3>(0, 0).transpose().cast<double>(),
                              v.block<1, 3>(1, 0).transpose().cast<double>(),
                              v.block<1, 3>(2, 0).transpose().cast<double>()};
      return [player](double t) { return (*player)(t); };
    };
    Session session(so);
    std::string error;
    ASSERT_TRUE(session.open("ball-beam", device, error)) << error;
    ASSERT_EQ(session.wait_started(), SessionPhase::kRunning) << session.message();
    while (session.running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    session.close();
    const auto& rows = session.kept();
    ASSERT_GT(rows.size(), 30000u);
    const scenes::BallBeamView last = engine::read_view<scenes::BallBeamView>(rows.back());
    double max_off = 0.0;
    for (const engine::HapticSnapshot& s : rows)
      max_off = std::max(max_off, std::hypot(engine::read_view_member(s, &scenes::BallBeamView::ball_on_plate_m)[0],
                                             engine::read_view_member(s, &scenes::BallBeamView::ball_on_plate_m)[1]));
    EXPECT_EQ(last.falls, 0) << device;
    EXPECT_GT(last.balance_s, 30.0) << device << ": one ball, kept from its drop to the end";
    EXPECT_LT(max_off, 0.15) << device;
    ASSERT_GT(player->frames, 600);
    const double mean_error_m = player->error_sum_m / player->frames;
    // over the second half of each hold (a ball left at the centre is 50 mm away)
    EXPECT_LT(mean_error_m, 0.01) << device << ": the ball held within a centimetre of each place";
    EXPECT_GT(player->pixels_moved, 100) << device << ": the player did play";
    std::printf("%s: %ld pixels moved, ball %.1f mm from the player's aim on average, %.0f mm out at most\n", device,
                player->pixels_moved, 1e3 * mean_error_m, 1e3 * max_off);
  }
}

}  // namespace
}  // namespace falconry::app
