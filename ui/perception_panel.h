#pragma once
/// @file
/// @brief Perception panel: top-k room classes of the current view, the fused distribution of its
/// room, and same-room scores against earlier cameras (with the 0.5 joining threshold).
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Draws the panel (read-only: nothing to click).
void draw_perception_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
