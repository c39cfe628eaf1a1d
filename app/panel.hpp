// The ImGui panel: scene and device (switched without restarting), device
// status, every gain and limit (seed value, bounds, exact entry, reset,
// presets), live plots and recording. Pure ImGui calls: the desktop window and
// a headless frame draw the same panel.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/guided_wall.hpp"
#include "app/session.hpp"
#include "app/zwidth_demo.hpp"

namespace falconry::app {

// what the plots show: the last kHistory frames' samples of the snapshot
struct PlotHistory {
  static constexpr int kHistory = 600;
  struct Series {
    std::array<float, kHistory> v{};
  };
  int count = 0;
  int next = 0;
  std::array<Series, 3> force, torque, position;
  std::array<Series, 9> joint;
  Series t_s, dissipated_J;  // the passivity observer's (engine::dissipated_energy_J)
  Series disturbed;          // 1 where engine::energy_disturbed
  void add(const engine::HapticSnapshot& s);
  // oldest first, into `out` (count values)
  void ordered(const Series& series, std::vector<float>& out) const;
};

// What the passivity observer saw over a history: the largest fall of the
// port's dissipated energy below its highest before it (energy the rendering
// generated), over how many seconds.
struct EnergyTrend {
  double generated_J = 0.0;
  double seconds = 0.0;
  // faults, stalls and ramps within the history: a fall across one is left out
  int disturbances = 0;
};
EnergyTrend energy_trend(const PlotHistory& history);
// the panel's words for it: engine::kGeneratingSome_J and kGeneratingMuch_J

struct PanelState {
  std::string scene;
  std::string device;
  std::string preset_path = "falconry-out/falconry-preset.toml";  // the window starts it in its --out folder
  std::string record_path = "falconry-out/recording.csv";  // the window starts it in its --out folder
  std::string message;  // the last action's result
  double replay_t_s = -1.0;  // >= 0: a headless frame of a finished run, at this time of it
  bool screenshot_requested = false;
  // the switch button only asks: the window switches between frames, when
  // nothing of this frame (the snapshot it shows) is still in use
  bool switch_requested = false;
  bool vsync = true;
  float width = 0.0f;  // the panel's, as the user dragged it (0: the frame's default)
  // the emulated hand's mouse: times the scene's resolution (0.1 to 10)
  float mouse_sensitivity = 1.0f;
  bool show_help = false;
  PlotHistory history;
  // The Z-width map the Tune section draws the wall's gains on: read from this
  // folder (the window's --out, where `falconry demo zwidth` writes one) when
  // the panel is first drawn, after a switch, and on "read again"; none: the
  // passivity bound alone.
  std::filesystem::path map_folder;
  bool map_read = false;
  bool have_map = false;
  ZWidthMap zwidth_map;
  std::string map_error;  // why the folder's map could not be read
  // the guided wall demo, while it runs (the wall only); its tries go to
  // <map_folder>/guided_wall.csv
  std::optional<GuidedWall> guide;
  std::string guide_who = "student";
  std::string guide_error;  // the last failed write, said once
  std::size_t guide_flushed_at = 0;  // the closed tries when it last wrote
  scenes::ParamValues guide_started_params{};  // the gains the demo began with ("end" puts them back)
  bool guide_started_controller = false;
  std::size_t guide_written = 0;  // tries of the demos ended so far, for the exit's line
  std::filesystem::path guide_csv;
  // each named widget's rectangle (x, y, w, h) in window pixels, for UI tests
  bool map_widgets = false;
  std::map<std::string, std::array<float, 4>> widgets;
};

// Draws the panel inside the current ImGui frame. May call session.open(),
// publish gains and limits, start and stop recordings.
// Draws the panel inside the current ImGui frame. It may publish gains and
// limits and start and stop recordings; a switch of scene or device it only
// requests (switch_requested).
// `width` x `height`: the window; the panel takes `panel_width` on its right
void draw_panel(Session& session, PanelState& state, const engine::HapticSnapshot* latest, float width,
                float height, float panel_width);

// the guided demo's file, in the map's folder
inline constexpr const char* kGuidedCsv = "guided_wall.csv";
// at the window's end: the guided demo's last try written, and said on `out`
// (false and said on `err` when it could not be)
bool finish_guide(PanelState& state, std::ostream& out, std::ostream& err);

// the scene's line (a score) in the top-left corner
// `scene_width`: the window's width left of the panel (UI points)
void draw_overlay(const std::string& text, float scene_width);

// F1: keys and mouse
void draw_help(PanelState& state);

}  // namespace falconry::app
