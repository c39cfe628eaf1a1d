#include "app/frame.hpp"

#include <algorithm>

#include <imgui.h>
#include <imgui_impl_opengl3.h>

namespace falconry::app {

void draw_frame(Platform& platform, engine::Renderer& renderer, Session& session, PanelState& panel,
                const engine::HapticSnapshot* s, const FrameOptions& o) {
  engine::DrawList list;
  if (s && session.scene()) {
    session.scene()->draw(*s, list);
    if (o.extra) list.items.insert(list.items.end(), o.extra->items.begin(), o.extra->items.end());
  }
  // the scene left of the panel, in framebuffer pixels
  const int w = platform.width(), h = platform.height();
  const float pixels_per_point = static_cast<float>(w) / std::max(1.0f, platform.ui_width());
  const float panel_w = o.panel_width > 0.0f && panel.width > 0.0f ? panel.width : o.panel_width;
  const int scene_w = std::max(1, w - static_cast<int>(panel_w * pixels_per_point));
  renderer.render(list, engine::render_view(o.view, scene_w, h), scene_w, h);
  ImGui_ImplOpenGL3_NewFrame();
  platform.new_ui_frame();
  ImGui::NewFrame();
  if (o.panel_width > 0.0f) draw_panel(session, panel, s, platform.ui_width(), platform.ui_height(), o.panel_width);
  draw_help(panel);
  if (s && session.scene()) draw_overlay(session.scene()->overlay(*s), platform.ui_width() - (o.panel_width > 0.0f ? panel_w : 0.0f));
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace falconry::app
