#include "app/window_app.hpp"

#include <cstdlib>
#include <fstream>
#include <thread>
#include <ostream>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "app/panel.hpp"
#include "app/session.hpp"
#include "engine/haptic_loop.hpp"
#include "engine/plot.hpp"
#include "engine/render/renderer.hpp"
#include "engine/render/gl.hpp"
// after our GL macros, and without GLFW's own GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace falconry::app {

namespace {

using engine::Mat4f;
using engine::Vec3f;

constexpr float kPanelWidth = 420.0f;
constexpr float kWorkspace_m = 0.06f;  // the mouse keeps the grip target within this of the centre

struct Input {
  double wheel = 0.0;
  bool quit = false, help = false, screenshot = false, vsync = false, camera = false;
};

Input& input_of(GLFWwindow* w) { return *static_cast<Input*>(glfwGetWindowUserPointer(w)); }

Image read_framebuffer(int w, int h) {
  Image im;
  im.width = w;
  im.height = h;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  im.rgb.resize(rgb.size());
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y)
    std::copy_n(rgb.data() + (static_cast<std::size_t>(h) - 1 - y) * row, row, im.rgb.data() + y * row);
  return im;
}

void write_ui_map(const std::filesystem::path& path, const PanelState& st) {
  std::ofstream f(path.string() + ".tmp");
  for (const auto& [name, r] : st.widgets) f << name << ' ' << r[0] << ' ' << r[1] << ' ' << r[2] << ' ' << r[3] << '\n';
  f.close();
  std::error_code ec;
  std::filesystem::rename(path.string() + ".tmp", path, ec);  // whole or not at all
}

}  // namespace

int run_window(const WindowOptions& o, std::ostream& out, std::ostream& err) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return kNoDisplay;
  // a pinned haptic thread gets its CPU to itself: this thread and the GL
  // driver's (started with the context) keep to the others
  if (o.config.haptic_cpu >= 0) {
    std::string why;
    if (!engine::avoid_cpu(o.config.haptic_cpu, why)) err << "falconry: renderer not moved: " << why << '\n';
  }
  glfwSetErrorCallback([](int, const char*) {});
  if (!glfwInit()) return kNoDisplay;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(1280, 800, "Falconry", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return kNoDisplay;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  std::string error;
  if (!gl::load(reinterpret_cast<gl::ProcAddress>(glfwGetProcAddress), error)) {
    err << "falconry: " << error << '\n';
    glfwDestroyWindow(window);
    glfwTerminate();
    return 2;
  }
  int code = 0;
  {
    engine::Renderer renderer;
    if (!renderer.init(error)) {
      err << "falconry: " << error << '\n';
      glfwTerminate();
      return 2;
    }
    Input input;
    glfwSetWindowUserPointer(window, &input);
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) { input_of(w).wheel += dy; });
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
      if (action != GLFW_PRESS) return;
      Input& in = input_of(w);
      if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard && key != GLFW_KEY_ESCAPE) return;
      if (key == GLFW_KEY_ESCAPE) in.quit = true;
      if (key == GLFW_KEY_F1) in.help = true;
      if (key == GLFW_KEY_F12) in.screenshot = true;
      if (key == GLFW_KEY_V) in.vsync = true;
      if (key == GLFW_KEY_C) in.camera = true;
    });
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains to the callbacks above
    ImGui_ImplOpenGL3_Init("#version 330 core");

    SessionOptions so;
    so.config = o.config;
    so.clock = o.clock;
    so.spin_us = o.spin_us;
    Session session(so);
    install_interrupt_handler();
    PanelState panel;
    panel.scene = o.scene;
    panel.device = o.device;
    panel.map_widgets = !o.ui_map.empty();
    if (!session.open(o.scene, o.device, error)) {
      err << "falconry: " << error << '\n';
      code = 2;
    }
    out << "window: OpenGL " << gl::version() << " on " << gl::renderer() << '\n' << std::flush;

    engine::OrbitCamera orbit;
    engine::WalkCamera walk;
    bool walking = false;
    if (session.scene()) session.scene()->home_camera(orbit);
    devices::HandPose target;
    double last_x = 0, last_y = 0;
    glfwGetCursorPos(window, &last_x, &last_y);
    bool vsync = true;
    int frame = 0;
    auto last = std::chrono::steady_clock::now();
    bool last_frame = false;
    while (code == 0 && !last_frame) {
      glfwPollEvents();
      last_frame = glfwWindowShouldClose(window) || input.quit || interrupted() || (o.frames > 0 && frame + 1 >= o.frames);
      const auto now = std::chrono::steady_clock::now();
      const float dt = std::chrono::duration<float>(now - last).count();
      last = now;
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      if (w <= 0 || h <= 0) {  // minimised: nothing to draw
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      // a switch asked for in the last frame, now that nothing of it is in use
      if (panel.switch_requested) {
        panel.switch_requested = false;
        std::string why;
        panel.message = session.open(panel.scene, panel.device, why)
                            ? "switched to " + panel.scene + " on " + panel.device
                            : why;
        if (session.scene()) session.scene()->home_camera(orbit);
        panel.history = PlotHistory{};
      }

      // --- mouse and keys, unless the panel has them ---
      const ImGuiIO& io = ImGui::GetIO();
      double x = 0, y = 0;
      glfwGetCursorPos(window, &x, &y);
      const float dx = static_cast<float>(x - last_x), dy = static_cast<float>(y - last_y);
      last_x = x;
      last_y = y;
      if (input.help) panel.show_help = !panel.show_help;
      if (input.vsync) panel.vsync = !panel.vsync;
      if (input.camera) walking = !walking;
      if (input.screenshot) panel.screenshot_requested = true;
      input.help = input.vsync = input.camera = input.screenshot = false;
      const Mat4f view = walking ? walk.view() : orbit.view();
      const Vec3f right = view.block<1, 3>(0, 0).transpose(), up = view.block<1, 3>(1, 0).transpose(),
                  back = view.block<1, 3>(2, 0).transpose();
      devices::OperatorHand* hand = session.rig() ? session.rig()->hand() : nullptr;
      if (!io.WantCaptureMouse) {
        const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
        const bool ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS;
        const float metres_per_px = 0.0012f * orbit.distance_m;
        if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
          target.position_m += (metres_per_px * (dx * right - dy * up)).cast<double>();
        if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
          target.orientation = (Eigen::AngleAxisd(0.01 * dx, up.cast<double>()) *
                                Eigen::AngleAxisd(0.01 * dy, right.cast<double>()) * target.orientation)
                                   .normalized();
        if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
          if (walking) walk.look(-0.005f * dx, -0.005f * dy);
          else if (shift) orbit.pan(-0.002f * dx, 0.002f * dy);
          else orbit.orbit(-0.008f * dx, 0.008f * dy);
        }
        if (input.wheel != 0.0) {
          if (ctrl || !hand) orbit.zoom(std::pow(0.9f, static_cast<float>(input.wheel)));
          else target.position_m -= (0.004 * input.wheel) * back.cast<double>();  // away from the viewer
        }
      }
      input.wheel = 0.0;
      if (walking && !io.WantCaptureKeyboard) {
        auto key = [&](int k) { return glfwGetKey(window, k) == GLFW_PRESS ? 1.0f : 0.0f; };
        const float v = 1.5f * dt;
        walk.walk(v * (key(GLFW_KEY_W) - key(GLFW_KEY_S)), v * (key(GLFW_KEY_D) - key(GLFW_KEY_A)),
                  v * (key(GLFW_KEY_E) - key(GLFW_KEY_Q)));
      }
      target.position_m = target.position_m.cwiseMax(-kWorkspace_m).cwiseMin(kWorkspace_m);
      if (hand && !hand->scripted()) hand->set_target(target);

      // --- the frame ---
      const engine::HapticSnapshot* s = session.latest();
      engine::DrawList list;
      if (s && session.scene()) {
        panel.history.add(*s);
        session.scene()->draw(*s, list);
        if (hand) list.add(engine::Primitive::kSphere,
                           engine::pose_matrix(target.position_m.cast<float>(), Eigen::Quaternionf::Identity(),
                                               Vec3f::Constant(0.004f)),
                           engine::Colour(0.9f, 0.9f, 1.0f, 0.35f), false);
      }
      // the scene left of the panel (framebuffer pixels may be more than window pixels)
      int ww = 0, wh = 0;
      glfwGetWindowSize(window, &ww, &wh);
      const int scene_w = std::max(1, w - static_cast<int>(kPanelWidth * static_cast<float>(w) / std::max(1, ww)));
      renderer.render(list, engine::render_view(view, scene_w, h), scene_w, h);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      draw_panel(session, panel, s, static_cast<float>(ww), static_cast<float>(wh), kPanelWidth);
      draw_help(panel);
      if (s && session.scene()) draw_overlay(session.scene()->overlay(*s));
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (panel.screenshot_requested) {
        panel.screenshot_requested = false;
        const auto path = o.config.out / ("screenshot_" + std::to_string(frame) + ".png");
        std::error_code ec;
        std::filesystem::create_directories(o.config.out, ec);
        const Status st = write_png(path, read_framebuffer(w, h));
        panel.message = st ? "wrote " + path.string() : st.message();
      }
      if (!o.screenshot.empty() && last_frame) {
        std::error_code ec;
        if (o.screenshot.has_parent_path()) std::filesystem::create_directories(o.screenshot.parent_path(), ec);
        if (Status st = write_png(o.screenshot, read_framebuffer(w, h)); !st) err << "falconry: " << st.message() << '\n';
      }
      if (vsync != panel.vsync) {
        vsync = panel.vsync;
        glfwSwapInterval(vsync ? 1 : 0);
      }
      glfwSwapBuffers(window);
      if (panel.map_widgets && frame % 10 == 9) write_ui_map(o.ui_map, panel);
      ++frame;
    }
    // what the haptic thread ended with, then everything at zero
    if (const engine::HapticSnapshot* s = session.latest(); s && session.scene()) {
      out << "haptic thread:";
      const auto& params = session.scene()->params();
      for (std::size_t i = 0; i < params.size(); ++i) out << ' ' << params[i].key << '=' << s->params[i];
      out << " (" << s->params_applied << " sets taken)\n";
    }
    session.close();
    if (session.rig()) {
      const devices::DeviceOutput& d = session.rig()->device().output();
      out << "exit: " << frame << " frames; device output at exit |F| = " << d.force_N.norm()
          << " N, |tau| = " << d.torque_Nm.norm() << " N m\n" << std::flush;
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace falconry::app
