#include "app/headless_command.hpp"

#include <chrono>
#include <cstdio>
#include <ostream>
#include <thread>

#include "app/frame.hpp"
#include "app/offscreen_platform.hpp"
#include "app/panel.hpp"
#include "app/session.hpp"
#include "engine/render/gl_load.hpp"
#include "engine/render/renderer.hpp"

namespace falconry::app {

namespace {
constexpr int kFramePanelWidth = 300;  // of a 640-pixel frame: the scene keeps the larger part
}

int run_headless(const HeadlessOptions& o, std::ostream& out, std::ostream& err) {
  if (o.panel && o.width < 2 * kFramePanelWidth) {
    err << "falconry: frames with the panel must be at least " << 2 * kFramePanelWidth << " pixels wide (use --no-panel)\n";
    return 2;
  }
  // every tick of the run is kept in memory to render from: at most 5 minutes
  if (o.frames < 1 || o.frames / o.fps > max_kept_duration_s(o.config.rate_hz)) {
    err << "falconry: --frames must be 1 to " << static_cast<int>(max_kept_duration_s(o.config.rate_hz) * o.fps) << " (" << max_kept_duration_s(o.config.rate_hz) << " s at " << o.fps
        << " frames/s; got " << o.frames << ")\n";
    return 2;
  }
  if (Status s = make_run_folder(o.config.out); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  std::string error;
  auto platform = OffscreenPlatform::open(o.width, o.height, o.fps, error);
  engine::Renderer renderer;
  if (!platform || !renderer.init(error)) {
    err << "falconry: headless rendering is not available: " << error << '\n';
    return 2;
  }

  SessionOptions so;
  so.config = o.config;
  DeviceChoice choice;
  if (Status s = parse_device(o.device, choice); !s) {
    err << "falconry: " << s.message() << '\n';
    return 2;
  }
  so.clock = choice.emulated ? o.clock : "real";
  so.scripted = true;  // the scene's own player: on the ball and beam, one who keeps the ball on the plate
  so.duration = from_seconds(o.frames / o.fps);
  so.keep_every = 1;
  so.record_csv = o.config.out / (o.scene + "_run.csv");  // the run's rows under the run's name
  Session session(so);
  if (!session.open(o.scene, o.device, error)) {
    err << "falconry: " << error << '\n';
    return 2;
  }
  out << "headless: " << o.scene << " on " << session.device_name() << ", " << o.frames << " frames at " << o.fps
      << " frames/s of " << so.clock << " time, " << o.width << "x" << o.height << " (" << "OpenGL "
      << gl::version() << ")\n"
      << std::flush;
  const int code = session.run_and_report(out, err);
  // the frames are drawn from the rows kept in memory: a CSV that failed does not cost them
  const auto& rows = session.kept();
  if (rows.empty()) return code ? code : 2;

  engine::OrbitCamera camera;
  session.scene()->home_camera(camera);
  PanelState panel;
  panel.record_path = (o.config.out / "recording.csv").string();  // as the window's
  panel.preset_path = (o.config.out / "falconry-preset.toml").string();
  panel.scene = o.scene;
  panel.device = session.device_name();
  panel.map_folder = o.config.out;  // as the window's
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t row = 0;
  int written = 0;
  for (int k = 0; k < o.frames && !interrupted(); ++k) {
    // the snapshot at this frame's time
    const double t = k / o.fps;
    while (row + 1 < rows.size() && rows[row + 1].t_s <= t) {
      if (rows[row].tick % 16 == 0) panel.history.add(rows[row]);
      ++row;
    }
    camera.orbit(0.004f, 0.0f);  // a slow turn, so depth reads
    FrameOptions fo;
    fo.panel_width = o.panel ? static_cast<float>(kFramePanelWidth) : 0.0f;
    fo.view = camera.view();
    panel.replay_t_s = rows[row].t_s;
    draw_frame(*platform, renderer, session, panel, &rows[row], fo);
    char name[64];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    if (Status st = write_png(o.config.out / name, platform->read()); !st) {
      err << "falconry: " << st.message() << '\n';
      return 2;
    }
    ++written;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "wrote " << written << " frames to " << (o.config.out / "frame_*.png").string();
  if (written > 0) out << " (" << written / seconds << " frames/s rendered and written)";
  if (written < o.frames) out << ", stopped early by a signal: " << o.frames - written << " frames not written";
  out << '\n';
  // a run that failed or was stopped says what it kept, not that it wrote
  out << (code ? "kept " : "wrote ") << session.run_rows() << (code ? " rows in " : " rows to ")
      << so.record_csv.string() << '\n';
  return code;
}

}  // namespace falconry::app
