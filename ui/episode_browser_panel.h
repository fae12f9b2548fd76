#pragma once
/// @file
/// @brief Episode browser: metrics, failure-tag filters, the episode list (outcome, steps, stop
/// type, tags) and the stop-location confusion matrix; picking an episode sets ui.picked_episode.
#include <vector>

#include "ui/episode_view.h"
#include "ui/frame_layout.h"

namespace toponav::ui {

/// @brief Indices into list.outcomes that pass `tag` ("" = all) and, when set, the confusion cell
/// `cell` (goal code, stop code; '-' = none), `list.first` ones first.
std::vector<int> filter_episodes(const EpisodeList& list, const std::string& tag, std::pair<char, char> cell = {0, 0});

/// @brief Where the stop-location matrix's cells land (for clicks and tests): the goal codes down,
/// the stop codes across, each cell's rectangle.
struct ConfusionLayout {
  std::vector<char> goals, stops;
  std::vector<std::vector<PanelRect>> cells;  //!< [goal][stop]
};
ConfusionLayout confusion_layout(const engine::Metrics& m, const PanelRect& area, float label_w = 86.0f);

/// @brief The stop-location matrix large, over `area` (the episode views): full room names down
/// the side, codes across with their names in a key, a count in every cell, hover and click as in
/// the browser. Drawn when ui.confusion_large.
void draw_confusion_panel(const EpisodeList& list, UiState& ui, const PanelRect& area);

void draw_episode_browser_panel(const EpisodeList& list, UiState& ui, const PanelRect& panel);

}  // namespace toponav::ui
