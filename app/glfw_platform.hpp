// The desktop platform: a resizable GLFW window with an OpenGL 3.3 core
// context, ImGui's GLFW and OpenGL 3 backends on it, and what the user does
// (keys, mouse, wheel) between frames.
#pragma once

#include <cstdint>

#include <memory>
#include <string>

#include "app/platform.hpp"

struct GLFWwindow;

namespace falconry::app {

// what happened since the last frame
struct WindowInput {
  double wheel = 0.0;
  bool quit = false, help = false, screenshot = false, vsync = false, camera = false;
  float cursor_dx = 0.0f, cursor_dy = 0.0f;  // window points
  bool left = false, right = false, middle = false, shift = false, ctrl = false;
  // the walking camera's keys: W A S D Q E
  float forward = 0.0f, sideways = 0.0f, up = 0.0f;
  // an emulated device's buttons, held down: keys 1 to 4 (Space is button 1
  // too), a gamepad's A B X Y
  std::uint8_t device_buttons = 0;
  // a gamepad, when GLFW knows the first joystick as one: sticks -1..1 (y
  // down), triggers 0..1
  bool gamepad = false;
  float left_x = 0.0f, left_y = 0.0f, right_x = 0.0f, right_y = 0.0f, trigger_left = 0.0f, trigger_right = 0.0f;
  bool ui_wants_mouse = false, ui_wants_keyboard = false;  // the panel has them
};

class GlfwPlatform final : public Platform {
 public:
  // nullptr when there is no display to open a window on; nullptr and
  // `error` when there is one but its OpenGL is too old or cannot be loaded
  static std::unique_ptr<GlfwPlatform> open(int width, int height, std::string& error);
  ~GlfwPlatform() override;
  GlfwPlatform(const GlfwPlatform&) = delete;
  GlfwPlatform& operator=(const GlfwPlatform&) = delete;

  // polls events: what the user did since the last call
  WindowInput poll();
  bool closing() const;
  void present();
  void set_vsync(bool on);
  bool minimised() const { return width() <= 0 || height() <= 0; }

  int width() const override;
  int height() const override;
  float ui_width() const override;
  float ui_height() const override;
  void new_ui_frame() override;
  Image read() const override;

 private:
  GlfwPlatform() = default;
  struct Events;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Events> events_;
  double last_x_ = 0.0, last_y_ = 0.0;
};

}  // namespace falconry::app
