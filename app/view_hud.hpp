#pragma once
// The viewer's Dear ImGui HUD and key-binding help. Call between
// ImGui::NewFrame() and ImGui::Render(); widgets act through view_state.hpp.
#include "view_state.hpp"

namespace ossa::app {

/// Where the HUD window sits (pixels from the top-left corner) and its width;
/// fixed so that the tests know where to look for it.
inline constexpr float kHudX = 8.0f, kHudY = 8.0f, kHudWidth = 300.0f;

/// Draws the HUD (and the help window when s.show_help).
void drawHud(ViewState& s);

}  // namespace ossa::app
