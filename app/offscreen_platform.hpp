// The headless platform: an OSMesa buffer (no display) with ImGui's OpenGL 3
// backend on it; frames come at a fixed rate of a run's time.
#pragma once

#include <memory>
#include <string>

#include "app/platform.hpp"
#include "engine/render/offscreen.hpp"

namespace falconry::app {

class OffscreenPlatform final : public Platform {
 public:
  // nullptr and `error` when Mesa cannot give an OpenGL 3.3 core context
  static std::unique_ptr<OffscreenPlatform> open(int width, int height, double frames_per_s, std::string& error);
  ~OffscreenPlatform() override;
  OffscreenPlatform(const OffscreenPlatform&) = delete;
  OffscreenPlatform& operator=(const OffscreenPlatform&) = delete;

  int width() const override { return context_->width(); }
  int height() const override { return context_->height(); }
  float ui_width() const override { return static_cast<float>(width()); }
  float ui_height() const override { return static_cast<float>(height()); }
  void new_ui_frame() override;
  Image read() const override { return context_->read(); }

 private:
  OffscreenPlatform() = default;
  std::unique_ptr<engine::OffscreenContext> context_;
  double frame_s_ = 1.0 / 30.0;
};

}  // namespace falconry::app
