// The desktop app: a GLFW window with the scene, the ImGui panel and the mouse
// driving an emulated device. Resizable; Esc quits, F1 help, F12 screenshot,
// V vsync, C switches the orbit and walk cameras.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "app/config.hpp"
#include "scenes/scene_kind.hpp"

namespace falconry::engine {
struct HapticSnapshot;
}

namespace falconry::app {

struct WindowOptions {
  Config config;
  std::string scene = "wall";
  std::string device = "auto";
  std::string clock = "real";
  int spin_us = 0;
  int frames = 0;                    // > 0: quit after this many frames (tests, demos)
  std::filesystem::path ui_map;      // writes each panel widget's rectangle here (UI tests)
  std::filesystem::path screenshot;  // a PNG of the last frame (Esc, closed, or --frames)
  // a scene that is not in the registry (a teleoperation link's master end),
  // opened whatever scene the panel asks for (it outlives the window)
  const scenes::SceneKind* kind = nullptr;
  // a recording of every tick from when the loop runs to when the window
  // closes (teleop master --record; the panel can stop it); empty: none
  std::filesystem::path record;
  double duration_s = 0.0;  // > 0: the window closes this long after the loop starts running
  // each frame, the haptic thread's newest snapshot (render thread; a teleop master watches its link)
  std::function<void(const engine::HapticSnapshot&)> each_frame{};
};

// what run_window returns when there is no display to open a window on
inline constexpr int kNoDisplay = -1;

int run_window(const WindowOptions& options, std::ostream& out, std::ostream& err);

}  // namespace falconry::app
