#pragma once
/// @file
/// @brief Config panel: agent spec (G/P/M and their oracles), top-k, max steps; "re-run" sets
/// ui.rerun for the front end, which runs the episode again with ui.spec().
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

void draw_config_panel(UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
