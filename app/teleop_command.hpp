// `falconry teleop master|slave`: the two ends of a teleoperation link in
// two processes, on one machine or two, over Cyclone DDS (docs/network.md).
//
//   teleop master  the device and its haptic loop, here: a window (or
//                  --headless, with an emulated hand) showing the slave's
//                  scene as the slave publishes it, the link's figures in
//                  its corner; the panel's gains go to the slave
//   teleop slave   the scene, on the master's pose through the channel;
//                  headless, a status line a second
//
// Both ends announce themselves (reliable, kept for a late joiner) and
// refuse to work with an end whose channel, rate or protocol differs: exit 2
// with what to change. Either end may start first, leave and come back: the
// master's force is zero from the first tick past the link's deadline and
// ramps back when the slave returns; the slave holds its pose meanwhile.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

#include "app/config.hpp"
#include "engine/net/dds_link.hpp"
#include "scenes/teleop/teleop_scene.hpp"

namespace falconry::app {

struct TeleopOptions {
  Config config;
  std::string role;  // master | slave
  std::string scene = "needle";
  std::string device = "auto";  // the master's
  engine::net::DdsOptions dds{};
  scenes::TeleopLinkOptions link{};
  double duration_s = 0.0;  // 0: until Ctrl-C (or the window closes)
  bool headless = false;    // the master without a window: an emulated hand, for a while
  // the headless master's emulated hand: scripted (slow strokes down and up)
  // or still (held where it takes over)
  std::string operator_kind = "scripted";
  bool record = false;  // every tick to <out>/teleop_<role>.csv
  int frames = 0;                    // the master's window: quit after this many (0: when closed)
  std::filesystem::path screenshot;  // and a PNG of its last frame
};

int run_teleop(const TeleopOptions& options, std::ostream& out, std::ostream& err);

// what an end announces of itself: its role, its state ("starting",
// "running", "leaving") and what the other end must match
engine::net::SessionInfo teleop_session_info(const TeleopOptions& options, const std::string& role,
                                             const std::string& state);

// The headless master's scripted hand: strokes of `depth_m` straight down
// and back up, 4 s each way, after 4 s held still (the device homes, then the scene).
devices::PoseTrajectory teleop_strokes(double depth_m);
// how deep: the needle's home is 10 mm above the skin and the experiment's
// insertions go 25 mm below it (scenes/needle/needle_player.hpp)
inline constexpr double kTeleopStrokeDepth_m = 0.035;

}  // namespace falconry::app
