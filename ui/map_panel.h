#pragma once
/// @file
/// @brief Top-down map panel: the current floor's map (rooms coloured by type, viewpoints) with
/// the path so far, the episode's shortest path, the goal rooms' viewpoints, the predicted
/// subgoal and the agent drawn over it.
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Where the map image lands in the panel (aspect kept, centred).
PanelRect map_image_rect(const EpisodeView& view, const PanelRect& panel);

/// @brief Draws the panel; a placeholder when the building or its map is missing.
void draw_map_panel(const EpisodeView& view, const UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
