// What a frame of the app needs of the place it is drawn, after Dear ImGui's
// split of platform and renderer backends: a current GL context, its size,
// ImGui's frame on it, and its pixels. Two platforms: a GLFW window for
// people (glfw_platform.hpp) and an OSMesa buffer for headless runs
// (offscreen_platform.hpp); the frame (frame.hpp) is the same on both.
#pragma once

#include "core/image.hpp"

namespace falconry::app {

class Platform {
 public:
  virtual ~Platform() = default;
  // framebuffer pixels
  virtual int width() const = 0;
  virtual int height() const = 0;
  // the UI's coordinates (window points; framebuffer pixels may be more)
  virtual float ui_width() const = 0;
  virtual float ui_height() const = 0;
  // the platform backend's part of ImGui's new frame (input, display size, time)
  virtual void new_ui_frame() = 0;
  // what has been drawn, top row first
  virtual Image read() const = 0;
};

}  // namespace falconry::app
