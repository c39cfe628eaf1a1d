// One frame of the app, on any platform: the scene drawn from a snapshot left
// of the panel, the panel, the scene's line (a score) in the corner, the help.
#pragma once

#include "app/panel.hpp"
#include "app/platform.hpp"
#include "app/session.hpp"
#include "engine/render/draw_list.hpp"
#include "engine/render/renderer.hpp"

namespace falconry::app {

struct FrameOptions {
  float panel_width = 420.0f;  // UI points; 0: no panel
  engine::Mat4f view = engine::Mat4f::Identity();
  // drawn over the scene (the mouse's target), when given
  const engine::DrawList* extra = nullptr;
};

// Draws one frame into the platform's current context; the panel may publish
// gains, record, or ask for a switch (it does not switch).
void draw_frame(Platform& platform, engine::Renderer& renderer, Session& session, PanelState& panel,
                const engine::HapticSnapshot* snapshot, const FrameOptions& options);

}  // namespace falconry::app
