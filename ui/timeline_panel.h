#pragma once
/// @file
/// @brief Timeline: scrub, play/pause, step forward/back, jump to start/end; keyboard shortcuts
/// (←/→ step, Home/End jump, Space play/pause). Changes only ui.step / ui.playing.
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Advances ui.step while playing by the frame's `dt` (s); stops at the last step.
void advance_playback(UiState& ui, int steps, double dt);

/// @brief Draws the panel and applies its buttons and shortcuts (`keyboard`: this view owns them).
void draw_timeline_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel, bool keyboard = true);

}  // namespace toponav::ui
