#include "app/offscreen_platform.hpp"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

namespace falconry::app {

std::unique_ptr<OffscreenPlatform> OffscreenPlatform::open(int width, int height, double frames_per_s,
                                                           std::string& error) {
  auto context = engine::OffscreenContext::create(width, height, error);
  if (!context) return nullptr;
  std::unique_ptr<OffscreenPlatform> p(new OffscreenPlatform());
  p->context_ = std::move(context);
  p->frame_s_ = 1.0 / frames_per_s;
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplOpenGL3_Init("#version 330 core");
  return p;
}

OffscreenPlatform::~OffscreenPlatform() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

void OffscreenPlatform::new_ui_frame() {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(ui_width(), ui_height());
  io.DeltaTime = static_cast<float>(frame_s_);
}

}  // namespace falconry::app
