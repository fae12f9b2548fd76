#pragma once
/// @file
/// @brief Episode browser: metrics, failure-tag filters, the episode list (outcome, steps, stop
/// type, tags) and the stop-location confusion matrix; picking an episode sets ui.picked_episode.
#include <vector>

#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Indices into list.outcomes that pass `tag` ("" = all), `list.first` ones first.
std::vector<int> filter_episodes(const EpisodeList& list, const std::string& tag);

void draw_episode_browser_panel(const EpisodeList& list, UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
