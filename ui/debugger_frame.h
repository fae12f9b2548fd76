#pragma once
/// @file
/// @brief One debugger frame: every panel of one or two episode views (side by side, synchronised
/// by step) and, with an episode list, the browser and config sidebar. Call between
/// ImGui::NewFrame and ImGui::Render; the same call serves the window and the headless renderer.
#include <array>

#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

struct FrameInput {
  const EpisodeView* views[2] = {nullptr, nullptr};
  int view_count = 1;
  const EpisodeList* list = nullptr;  //!< non-null: show the browser + config sidebar
  bool sidebar = false;               //!< show the sidebar even without a list (live mode config)
};

/// @brief The layout draw_frame uses for a display of `width` × `height` px.
FrameLayout frame_layout(const FrameInput& in, float width, float height);

/// @brief Draws every panel. Each view's step is ui.step clamped to its own length.
void draw_frame(const FrameInput& in, UiState& ui, float width, float height);

/// @brief The colour to clear the display to before drawing a frame (0..1 RGB): the panels'
/// background, which they do not draw themselves.
std::array<float, 3> frame_background();

/// @brief The style the frames use (dark, square corners) and their font (DejaVu Sans 14 px when
/// installed — ImGui's 13 px bitmap font is hard to read in a video — else ImGui's own); call
/// once after ImGui::CreateContext, before the backend builds the font texture.
void apply_style();

}  // namespace toponav::ui
