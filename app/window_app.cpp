#include "app/window_app.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <optional>
#include <ostream>

#include <cmath>

#include "app/frame.hpp"
#include "app/glfw_platform.hpp"
#include "app/mouse_drag.hpp"
#include "app/panel.hpp"
#include "app/session.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/render/gl.hpp"
#include "engine/render/renderer.hpp"

namespace falconry::app {

namespace {

using engine::Mat4f;
using engine::Vec3f;

constexpr float kWindowPanelWidth = 420.0f;
constexpr float kWorkspace_m = 0.06f;  // the mouse keeps the grip target within this of the centre

Status write_ui_map(const std::filesystem::path& path, const PanelState& st) {
  const std::string tmp = path.string() + ".tmp";
  std::ofstream f(tmp);
  for (const auto& [name, r] : st.widgets) f << name << ' ' << r[0] << ' ' << r[1] << ' ' << r[2] << ' ' << r[3] << '\n';
  f.close();
  std::error_code ec;
  if (!f) {
    std::filesystem::remove(tmp, ec);
    return Status::error("cannot write the UI map '" + path.string() + "' (its folder, or a full disk?)");
  }
  std::filesystem::rename(tmp, path, ec);  // whole or not at all
  if (ec) return Status::error("cannot write the UI map '" + path.string() + "': " + ec.message());
  return Status::ok();
}

// into a folder that is there (F12's is the --out folder, made at the start)
Status write_screenshot(const std::filesystem::path& path, const Platform& platform) {
  return write_png(path, platform.read());
}

// the cameras and the emulated hand's target, as the mouse and keys move them
struct Controls {
  engine::OrbitCamera orbit;
  engine::WalkCamera walk;
  bool walking = false;
  devices::HandPose target;
  HeldButton left_button, right_button, middle_button;

  Mat4f view() const { return walking ? walk.view() : orbit.view(); }

  // left-drag moves the target in the view plane (or, where the scene asks,
  // in the floor plane, tilting a 5/6-DOF tool the same way), the wheel in
  // depth, right-drag turns it; middle-drag orbits (shift: pans) or looks
  // (walking). `m` times `sensitivity`: the grip's travel and turn per pixel.
  void steer(const WindowInput& in, float dt_s, bool have_hand, const scenes::MouseMapping& m, double sensitivity,
             bool tool_turns) {
    const Mat4f v = view();
    const Vec3f right = v.block<1, 3>(0, 0).transpose(), up = v.block<1, 3>(1, 0).transpose(),
                back = v.block<1, 3>(2, 0).transpose();
    const ViewAxes axes{right.cast<double>(), up.cast<double>(), back.cast<double>()};
    // every frame, so a press over the panel does not drag the next frame
    const bool drag_left = left_button.drags(in.left), drag_right = right_button.drags(in.right),
               drag_middle = middle_button.drags(in.middle);
    if (!in.ui_wants_mouse) {
      if (drag_left) left_drag(target, m, sensitivity, tool_turns, axes, in.cursor_dx, in.cursor_dy);
      if (drag_right) right_drag(target, m, sensitivity, axes, in.cursor_dx, in.cursor_dy);
      if (drag_middle) {
        if (walking) walk.look(-0.005f * in.cursor_dx, -0.005f * in.cursor_dy);
        else if (in.shift) orbit.pan(-0.002f * in.cursor_dx, 0.002f * in.cursor_dy);
        else orbit.orbit(-0.008f * in.cursor_dx, 0.008f * in.cursor_dy);
      }
      if (in.wheel != 0.0) {
        if (in.ctrl || !have_hand) orbit.zoom(std::pow(0.9f, static_cast<float>(in.wheel)));
        else push_away(target, m, sensitivity, axes, 16.0 * in.wheel);  // away from the viewer
      }
    }
    // a gamepad drives the hand as the mouse does: the left stick drags as
    // the left button, the right stick turns as the right button, the
    // triggers push and pull (the right away from the viewer)
    if (in.gamepad && have_hand) {
      const StickDrag l = stick_drag(in.left_x, in.left_y, dt_s), r = stick_drag(in.right_x, in.right_y, dt_s);
      left_drag(target, m, sensitivity, tool_turns, axes, l.dx_px, l.dy_px);
      right_drag(target, m, sensitivity, axes, r.dx_px, r.dy_px);
      push_away(target, m, sensitivity, axes, stick_drag(in.trigger_right - in.trigger_left, 0.0, dt_s).dx_px);
    }
    if (walking && !in.ui_wants_keyboard) {
      // a few seconds across what the orbit looked at: a room, or a device's workspace
      const float speed = std::max(0.05f, orbit.distance_m) * dt_s;
      walk.walk(speed * in.forward, speed * in.sideways, speed * in.up);
    }
    target.position_m = target.position_m.cwiseMax(-kWorkspace_m).cwiseMin(kWorkspace_m);
  }
};

}  // namespace

int run_window(const WindowOptions& o, std::ostream& out, std::ostream& err) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return kNoDisplay;
  if (!o.screenshot.empty() && o.screenshot == o.ui_map) {
    err << "falconry: --screenshot and --ui-map name the same file; give each its own\n";
    return 2;
  }
  // the files asked for at exit go into folders that are there: say so now, not after the run
  for (const std::filesystem::path& p : {o.screenshot, o.ui_map}) {
    if (p.empty()) continue;
    const std::string file = p.string();
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      err << "falconry: '" << file << "' is a folder; give a file name in it\n";
      return 2;
    }
    // the UI map is written beside and renamed over its name: never over a device or a pipe
    for (const std::string& name : {file, file + ".tmp"}) {
      if (std::filesystem::exists(name, ec) && !std::filesystem::is_regular_file(name, ec)) {
        err << "falconry: '" << name << "' is there and is not a regular file; give another name\n";
        return 2;
      }
    }
    // (a file in --out is fine: --out is made below)
    if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec) &&
        p.parent_path().lexically_normal() != o.config.out.lexically_normal()) {
      err << "falconry: the folder of '" << file << "' is not there; make it first\n";
      return 2;
    }
  }
  // F12's screenshots and the panel's recordings go into --out: made now, or said now
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  // a pinned haptic thread gets its CPU to itself: this thread and the GL
  // driver's (started with the context) keep to the others
  if (o.config.haptic_cpu >= 0) {
    std::string why;
    if (!engine::avoid_cpu(o.config.haptic_cpu, why)) err << "falconry: renderer not moved: " << why << '\n';
  }
  std::string error;
  auto platform = GlfwPlatform::open(1280, 800, error);
  if (!platform) {
    if (error.empty()) return kNoDisplay;
    err << "falconry: " << error << '\n';
    return 2;
  }
  engine::Renderer renderer;  // before the platform goes: it frees GL objects in its context
  if (!renderer.init(error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  SessionOptions so;
  so.config = o.config;
  so.clock = o.clock;
  so.spin_us = o.spin_us;
  so.hand = devices::firm_hand();  // the mouse's hand holds its aim (see HandFeel)
  so.kind = o.kind;
  Session session(so);
  PanelState panel;
  panel.scene = o.scene;
  panel.device = o.device;
  panel.record_path = (o.record.empty() ? o.config.out / "recording.csv" : o.record).string();
  panel.preset_path = (o.config.out / "falconry-preset.toml").string();  // beside them, not wherever it was started
  panel.map_widgets = !o.ui_map.empty();
  panel.map_folder = o.config.out;  // where `falconry demo zwidth` writes its map
  int code = 0;
  if (!session.open(o.scene, o.device, error)) {
    err << "falconry: " << error << '\n';
    code = 2;
  }
  out << "window: OpenGL " << gl::version() << " on " << gl::renderer() << '\n' << std::flush;

  Controls controls;
  if (session.scene()) session.scene()->home_camera(controls.orbit);
  bool vsync = true;
  int frame = 0;
  auto last = std::chrono::steady_clock::now();
  bool last_frame = false;
  bool ui_map_ok = true;
  bool record_started = o.record.empty();
  std::optional<std::chrono::steady_clock::time_point> running_since;
  while (code == 0 && !last_frame) {
    const WindowInput in = platform->poll();
    if (!running_since && session.phase() == SessionPhase::kRunning) running_since = std::chrono::steady_clock::now();
    if (o.duration_s > 0.0 && running_since &&
        std::chrono::steady_clock::now() - *running_since >= std::chrono::duration<double>(o.duration_s))
      last_frame = true;
    if (o.each_frame)
      if (const engine::HapticSnapshot* latest = session.latest()) o.each_frame(*latest);
    if (!record_started && session.phase() == SessionPhase::kRunning) {
      record_started = true;
      std::string why;
      if (session.start_recording(o.record, why)) out << "window: recording every tick to " << o.record.string() << '\n';
      else {
        err << "falconry: cannot record to " << o.record.string() << ": " << why << '\n';
        code = 2;
      }
    }
    last_frame = last_frame || platform->closing() || in.quit || interrupted() || (o.frames > 0 && frame + 1 >= o.frames);
    const auto now = std::chrono::steady_clock::now();
    const float dt = std::chrono::duration<float>(now - last).count();
    last = now;
    if (platform->minimised()) {  // nothing to draw
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    // a switch asked for in the last frame, now that nothing of it is in use
    if (panel.switch_requested) {
      panel.switch_requested = false;
      std::string why;
      panel.message =
          session.open(panel.scene, panel.device, why) ? "switched to " + panel.scene + " on " + panel.device : why;
      if (session.scene()) session.scene()->home_camera(controls.orbit);
      panel.history = PlotHistory{};
      panel.map_read = false;  // the map is looked for again (it may have been made since)
    }
    if (in.help) panel.show_help = !panel.show_help;
    if (in.vsync) panel.vsync = !panel.vsync;
    if (in.camera) {
      controls.walking = !controls.walking;
      // the walk starts where the orbit's eye is, looking where it looked
      if (controls.walking) {
        controls.walk.position = controls.orbit.eye();
        controls.walk.yaw_rad = controls.orbit.yaw_rad + static_cast<float>(M_PI);
        controls.walk.pitch_rad = -controls.orbit.pitch_rad;
      }
    }
    if (in.screenshot) panel.screenshot_requested = true;
    devices::OperatorHand* hand = session.rig() ? session.rig()->hand() : nullptr;
    const engine::HapticSnapshot* latest = session.latest();
    const scenes::MouseMapping mapping =
        session.scene() ? session.scene()->mouse(latest ? latest->params : session.published_params())
                        : scenes::MouseMapping{};
    const bool tool_turns = session.rig() && session.rig()->choice().kind != DeviceKind::kFalcon;
    controls.steer(in, dt, hand != nullptr, mapping, panel.mouse_sensitivity, tool_turns);
    // the aim stays within the hand's reach of the grip: pushed against what
    // the device cannot pass, it holds under the force limit and comes back
    // and within what the device reaches: the stylus' grips inside their sphere
    if (hand) session.rig()->keep_in_reach(controls.target);
    if (hand && latest) {
      // the stylus is held by both its grips: the hand's stiffness at the handle is theirs together
      keep_within_reach(controls.target, latest->tool_position_m,
                        mouse_lead_m(so.hand.grip.stiffness_N_m, session.rig()->grips(), session.limits().max_force_N));
    }
    if (hand && !hand->scripted()) {
      hand->set_target(controls.target);
      session.rig()->press_buttons(in.device_buttons);
    }

    const engine::HapticSnapshot* s = latest;
    if (s) panel.history.add(*s);
    engine::DrawList target;
    if (hand)
      target.add(engine::Primitive::kSphere,
                 engine::pose_matrix(controls.target.position_m.cast<float>(), Eigen::Quaternionf::Identity(),
                                     Vec3f::Constant(0.004f)),
                 engine::Colour(0.9f, 0.9f, 1.0f, 0.35f), false);
    FrameOptions fo;
    fo.panel_width = kWindowPanelWidth;
    fo.view = controls.view();
    fo.extra = &target;
    draw_frame(*platform, renderer, session, panel, s, fo);
    if (panel.screenshot_requested) {
      panel.screenshot_requested = false;
      const auto path = o.config.out / ("screenshot_" + std::to_string(frame) + ".png");
      const Status st = write_screenshot(path, *platform);
      panel.message = st ? "wrote " + path.string() : st.message();
    }
    if (!o.screenshot.empty() && last_frame) {
      if (Status st = write_screenshot(o.screenshot, *platform); !st) {
        err << "falconry: " << st.message() << '\n';
        code = 2;
      }
    }
    if (vsync != panel.vsync) {
      vsync = panel.vsync;
      platform->set_vsync(vsync);
    }
    platform->present();
    if (panel.map_widgets && (frame % 10 == 9 || last_frame)) {
      if (Status st = write_ui_map(o.ui_map, panel); !st && ui_map_ok) {
        err << "falconry: " << st.message() << '\n';  // said once; the exit code says it again
        ui_map_ok = false;
      }
    }
    ++frame;
  }
  // what the haptic thread ended with, then everything at zero
  if (const engine::HapticSnapshot* s = session.latest(); s && session.scene()) {
    out << "haptic thread:";
    const auto& params = session.scene()->params();
    for (std::size_t i = 0; i < params.size(); ++i) {
      out << ' ' << params[i].key << '=';
      if (params[i].is_choice()) out << params[i].choices[static_cast<std::size_t>(params[i].clamp(s->params[i]))];
      else out << s->params[i];
    }
    out << " (" << s->params_applied << " sets taken)\n";
  }
  if (!o.record.empty() && session.recording()) {
    std::string why;
    const std::uint64_t rows = session.stop_recording(&why);
    out << "wrote " << rows << " rows to " << o.record.string() << '\n';
    if (!why.empty()) {
      err << "falconry: " << why << '\n';
      code = 2;
    }
  }
  session.close();
  const bool guide_ok = finish_guide(panel, out, err);
  out << session.ended_reports() << session.report() << "exit: " << frame << " frames; " << session.exit_line() << '\n' << std::flush;
  return code ? code : ui_map_ok && guide_ok ? 0 : 2;
}

}  // namespace falconry::app
