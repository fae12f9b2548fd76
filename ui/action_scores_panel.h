#pragma once
/// @file
/// @brief Action scores panel: a bar per candidate and STOP (length = probability), masked actions
/// drawn as masked grey bars naming the rule, the chosen action and the teacher's marked.
#include <vector>

#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief The full-length bar area of each row: candidates in record order, then STOP.
std::vector<PanelRect> action_bar_rects(const PanelRect& panel, int rows);

/// @brief Draws the panel; a click on a row sets ui.clicked_candidate (-1 for STOP).
void draw_action_scores_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
