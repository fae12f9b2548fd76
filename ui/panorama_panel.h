#pragma once
/// @file
/// @brief Panorama panel: the equirectangular view at the step's (viewpoint, heading) with each
/// navigable candidate marked at its heading, coloured by its action score; the agent's heading,
/// the chosen and the teacher's action; optional depth / region overlays.
#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Where the panorama image lands in the panel (2:1, centred, as large as fits).
PanelRect panorama_image_rect(const PanelRect& panel);

/// @brief Screen column of a relative heading (radians, wrapped to [-π, π)) in an image rect:
/// the DESIGN.md convention (centre column = the agent's heading, clockwise to the right).
float panorama_column(const PanelRect& image, double rel_heading);
/// @brief Screen row of an elevation (radians; 0 = horizon, row 0 looks up).
float panorama_row(const PanelRect& image, double elevation);

/// @brief Radius of a candidate marker, px.
inline constexpr float kMarkerRadius = 7.0f;

/// @brief Draws the panel; a click on a marker sets ui.clicked_candidate.
void draw_panorama_panel(const EpisodeView& view, UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
