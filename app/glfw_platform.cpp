#include "app/glfw_platform.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <vector>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "engine/render/gl.hpp"
// after our GL macros, and without GLFW's own GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace falconry::app {

// key presses and the wheel, gathered by GLFW's callbacks between polls
struct GlfwPlatform::Events {
  WindowInput pending;
  // a device button's key tapped (pressed and let go between two frames) is
  // held this long from its press: a short tap still reaches the device
  static constexpr double kTapHeld_s = 0.1;
  std::array<double, 4> tapped_until{};  // glfwGetTime() seconds, per button
  static Events& of_window(GLFWwindow* w) { return *static_cast<Events*>(glfwGetWindowUserPointer(w)); }
  static WindowInput& of(GLFWwindow* w) { return of_window(w).pending; }
};

namespace {
// the device button (0 to 3) a key holds, or -1: keys 1 to 4, and Space for button 1
int device_button_of(int key) {
  if (key == GLFW_KEY_SPACE) return 0;
  return key >= GLFW_KEY_1 && key <= GLFW_KEY_4 ? key - GLFW_KEY_1 : -1;
}
}  // namespace

std::unique_ptr<GlfwPlatform> GlfwPlatform::open(int width, int height, std::string& error) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return nullptr;
  glfwSetErrorCallback([](int, const char*) {});
  if (!glfwInit()) return nullptr;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(width, height, "Falconry", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return nullptr;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  if (!gl::load(reinterpret_cast<gl::ProcAddress>(glfwGetProcAddress), error)) {
    glfwDestroyWindow(window);
    glfwTerminate();
    return nullptr;
  }
  std::unique_ptr<GlfwPlatform> p(new GlfwPlatform());
  p->window_ = window;
  p->events_ = std::make_unique<Events>();
  glfwSetWindowUserPointer(window, p->events_.get());
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) { Events::of(w).wheel += dy; });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    WindowInput& in = Events::of(w);
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard && key != GLFW_KEY_ESCAPE) return;
    if (key == GLFW_KEY_ESCAPE) in.quit = true;
    if (key == GLFW_KEY_F1) in.help = true;
    if (key == GLFW_KEY_F12) in.screenshot = true;
    if (key == GLFW_KEY_V) in.vsync = true;
    if (key == GLFW_KEY_C) in.camera = true;
    if (const int b = device_button_of(key); b >= 0)
      Events::of_window(w).tapped_until[static_cast<std::size_t>(b)] = glfwGetTime() + Events::kTapHeld_s;
  });
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains to the callbacks above
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glfwGetCursorPos(window, &p->last_x_, &p->last_y_);
  return p;
}

GlfwPlatform::~GlfwPlatform() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

WindowInput GlfwPlatform::poll() {
  glfwPollEvents();
  WindowInput in = events_->pending;
  events_->pending = WindowInput{};
  double x = 0, y = 0;
  glfwGetCursorPos(window_, &x, &y);
  in.cursor_dx = static_cast<float>(x - last_x_);
  in.cursor_dy = static_cast<float>(y - last_y_);
  last_x_ = x;
  last_y_ = y;
  auto down = [&](int button) { return glfwGetMouseButton(window_, button) == GLFW_PRESS; };
  auto key = [&](int k) { return glfwGetKey(window_, k) == GLFW_PRESS; };
  in.left = down(GLFW_MOUSE_BUTTON_LEFT);
  in.right = down(GLFW_MOUSE_BUTTON_RIGHT);
  in.middle = down(GLFW_MOUSE_BUTTON_MIDDLE);
  in.shift = key(GLFW_KEY_LEFT_SHIFT);
  in.ctrl = key(GLFW_KEY_LEFT_CONTROL);
  in.forward = static_cast<float>(key(GLFW_KEY_W)) - static_cast<float>(key(GLFW_KEY_S));
  in.sideways = static_cast<float>(key(GLFW_KEY_D)) - static_cast<float>(key(GLFW_KEY_A));
  in.up = static_cast<float>(key(GLFW_KEY_E)) - static_cast<float>(key(GLFW_KEY_Q));
  in.ui_wants_mouse = ImGui::GetIO().WantCaptureMouse;
  in.ui_wants_keyboard = ImGui::GetIO().WantCaptureKeyboard;
  if (!in.ui_wants_keyboard) {
    const int keys[5] = {GLFW_KEY_1, GLFW_KEY_2, GLFW_KEY_3, GLFW_KEY_4, GLFW_KEY_SPACE};
    for (const int k : keys)
      if (key(k)) in.device_buttons = static_cast<std::uint8_t>(in.device_buttons | (1u << device_button_of(k)));
    const double now = glfwGetTime();
    for (std::size_t b = 0; b < 4; ++b)
      if (events_->tapped_until[b] > now) in.device_buttons = static_cast<std::uint8_t>(in.device_buttons | (1u << b));
  }
  if (GLFWgamepadstate pad; glfwJoystickIsGamepad(GLFW_JOYSTICK_1) && glfwGetGamepadState(GLFW_JOYSTICK_1, &pad)) {
    in.gamepad = true;
    in.left_x = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
    in.left_y = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
    in.right_x = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_X];
    in.right_y = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_Y];
    // GLFW's triggers rest at -1
    in.trigger_left = 0.5f * (pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] + 1.0f);
    in.trigger_right = 0.5f * (pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] + 1.0f);
    const int pad_buttons[4] = {GLFW_GAMEPAD_BUTTON_A, GLFW_GAMEPAD_BUTTON_B, GLFW_GAMEPAD_BUTTON_X,
                                GLFW_GAMEPAD_BUTTON_Y};
    for (int b = 0; b < 4; ++b)
      if (pad.buttons[pad_buttons[b]] == GLFW_PRESS) in.device_buttons = static_cast<std::uint8_t>(in.device_buttons | (1u << b));
  }
  return in;
}

bool GlfwPlatform::closing() const { return glfwWindowShouldClose(window_); }
void GlfwPlatform::present() { glfwSwapBuffers(window_); }
void GlfwPlatform::set_vsync(bool on) { glfwSwapInterval(on ? 1 : 0); }

int GlfwPlatform::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}
int GlfwPlatform::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}
float GlfwPlatform::ui_width() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return static_cast<float>(w);
}
float GlfwPlatform::ui_height() const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return static_cast<float>(h);
}

void GlfwPlatform::new_ui_frame() { ImGui_ImplGlfw_NewFrame(); }

Image GlfwPlatform::read() const {
  const int w = width(), h = height();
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

}  // namespace falconry::app
